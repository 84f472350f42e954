#pragma once

#include <string>

namespace tractor_coop {

/// What a link channel carries; each kind has its own LCM type inside the envelope.
enum class ChannelKind { TractorState, CoopCommand, Heartbeat };

/// LCM channel of `sender`'s packets of one kind: "<prefix>/<sender>/STATE", ".../COMMAND",
/// ".../HEARTBEAT" (default prefix "TRACTOR_COOP"). Each side subscribes only to its peer's
/// channels, so its own packets, which multicast loops back, never reach it.
std::string channelName(const std::string& prefix, const std::string& sender, ChannelKind kind);

/// The envelope payload_type that belongs on a channel of this kind.
int payloadTypeOf(ChannelKind kind);

/// Throws InvalidInput unless `id` is a usable tractor / sender id: 1..32 characters from
/// [A-Za-z0-9_-] (it becomes part of channel names and of the authenticated data).
void requireValidSenderId(const std::string& name, const std::string& id);

}  // namespace tractor_coop

# Defaults of one link endpoint (tractor_coop_link, docs/link.md). Node parameters use the same
# names under the node's private namespace. This file is RT1's side; RT2 swaps self_id/peer_id.
link:
  self_id: rt1
  peer_id: rt2
  channel_prefix: TRACTOR_COOP
  lcm_url: "udpm://239.255.76.67:7667?ttl=0"   # ttl=1 between two tractor computers
  key_file: /etc/tractor_coop/pair.key         # 32 raw bytes, mode 0600 (tractor_coop_keygen)
  heartbeat_period_s: 0.1
  max_packet_bytes: 1400
  watchdog:
    timeout_s: 0.5
    resume_after_s: 1.0
  replay:
    window: 0
    max_candidate_boots: 3
    max_retired_boots: 16

# RT1's end of the radio link between the two tractor computers (tractor_coop_link, docs/link.md;
# the keys are those of tractor_coop_link/config/link.yaml). launch/field_rt1.launch passes it as
# the link_client's ~link_config; its key_file and lcm_url args override the values here.
link:
  self_id: rt1
  peer_id: rt2
  channel_prefix: TRACTOR_COOP
  lcm_url: "udpm://239.255.76.67:7667?ttl=1"   # ttl=1: the packets must cross to the other computer
  key_file: /etc/tractor_coop/pair.key         # the same 32-byte key on both tractors, mode 0600
  heartbeat_period_s: 0.1
  max_packet_bytes: 1400
  watchdog:
    timeout_s: 0.5        # silent link this long: both tractors stop
    resume_after_s: 1.0   # healthy this long again: they resume
  replay:
    window: 0
    max_candidate_boots: 3
    max_retired_boots: 16

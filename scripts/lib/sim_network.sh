# Sourced by scripts/lib/common.sh (scripts/run, scripts/test, scripts/bench, scripts/snapshot) and
# scripts/lib/systest_env.sh (each system test): one network set-up for every simulation on one host.

# The ROS network of a simulation on this one host: every node advertises 127.0.0.1 and the masters
# are reached at 127.0.0.1, so no host name has to resolve (a container or a debootstrap chroot may
# have no /etc/hosts entry for its host name: nodes then advertise URIs nobody can reach, and nothing
# but "no metrics were written" says so). roslaunch itself still resolves "localhost" (its local
# machine) and cannot start without it: that is checked here and named. Prints the problem and
# returns non-zero when "localhost" does not resolve. Network-namespace tests (netns.sh) set their
# own per-host addresses.
sim_network_env() {
  export ROS_HOSTNAME=127.0.0.1
  unset ROS_IP
  if ! getent ahosts localhost > /dev/null 2>&1; then
    sim_network_problem >&2
    return 1
  fi
}

# The message for a host where "localhost" does not resolve: what is wrong and what to do.
sim_network_problem() {
  local hosts="no 'localhost' entry in /etc/hosts"
  [ -e /etc/hosts ] || hosts="no /etc/hosts at all"
  echo "the host name 'localhost' does not resolve on this machine ($hosts), and roslaunch needs it even" \
    "for a simulation on one host. Fix: echo '127.0.0.1 localhost' >> /etc/hosts (a minimal chroot or" \
    "container may lack the file)."
}

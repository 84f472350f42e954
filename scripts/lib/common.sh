# Shared by scripts/run, scripts/test, scripts/bench: install what is missing, build the workspace.
# Sourced, not executed.
set -euo pipefail

REPO_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
WS_DIR="$REPO_DIR/catkin_ws"
# Debian's python3 must win: another python3 may come first on PATH (pyenv), and ROS's Python
# modules and pluginlib's CMake step only work with /usr/bin/python3.
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"
export ROS_HOME="${ROS_HOME:-$REPO_DIR/catkin_ws/build/ros_home}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"

log() { printf '[%s] %s\n' "$(basename "$0")" "$*" >&2; }
die() { log "error: $*"; exit 1; }

# sim_network_env: the ROS network of a simulation on this host (scripts/lib/sim_network.sh).
# shellcheck source=sim_network.sh
source "$REPO_DIR/scripts/lib/sim_network.sh"

# Installs the Debian packages listed in scripts/lib/debian-packages.txt that are not installed yet.
# A second run finds nothing missing and touches nothing.
ensure_packages() {
  local wanted missing=()
  wanted=$(sed -e 's/#.*//' "$REPO_DIR/scripts/lib/debian-packages.txt" | tr -s ' \t\n' ' ')
  for pkg in $wanted; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "all $(echo $wanted | wc -w) Debian packages present"
    return 0
  fi
  [ "$(id -u)" -eq 0 ] || die "missing packages (${missing[*]}) and not root: run as root or install them"
  log "installing ${#missing[@]} missing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# Builds the catkin workspace (Release). Extra arguments go to catkin_make (e.g. a target).
# Developers may restrict the build with TRACTOR_COOP_ONLY_PACKAGES="pkg_a;pkg_b" (CI never does).
build_workspace() {
  cd "$WS_DIR"
  mkdir -p src
  [ -e src/CMakeLists.txt ] || ln -s /usr/share/catkin/cmake/toplevel.cmake src/CMakeLists.txt
  log "building the workspace (catkin_make, Release)"
  catkin_make -j"$(nproc)" \
    -DCMAKE_BUILD_TYPE=Release \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=ON \
    -DCATKIN_WHITELIST_PACKAGES="${TRACTOR_COOP_ONLY_PACKAGES:-}" "$@" > "$WS_DIR/build.log" 2>&1 || {
      tail -n 60 "$WS_DIR/build.log" >&2
      die "build failed (full log: $WS_DIR/build.log)"
    }
  cd "$REPO_DIR"
}

# The sanitizer variant (scripts/test --sanitize): the core, CAN and link packages (and the two they
# need) with -DTRACTOR_COOP_SANITIZE=ON (-fsanitize=address,undefined) in their own build and devel
# space (catkin_ws/build_sanitize, devel_sanitize), so the normal build is untouched; then their
# gtests one at a time through catkin's run_tests (a test that crashes gets a failure result).
SANITIZE_PACKAGES="tractor_coop_msgs;tractor_coop_core;tractor_coop_ros;tractor_coop_can;tractor_coop_link"
run_sanitized_gtests() {
  local b="$WS_DIR/build_sanitize" d="$WS_DIR/devel_sanitize"
  cd "$WS_DIR"
  mkdir -p src
  [ -e src/CMakeLists.txt ] || ln -s /usr/share/catkin/cmake/toplevel.cmake src/CMakeLists.txt
  log "building the sanitizer variant (ASan + UBSan) in $b"
  catkin_make --build "$b" -DCATKIN_DEVEL_PREFIX="$d" -j"$(nproc)" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRACTOR_COOP_SANITIZE=ON \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=ON -DCATKIN_WHITELIST_PACKAGES="$SANITIZE_PACKAGES" tests > "$WS_DIR/build_sanitize.log" 2>&1 || {
      tail -n 60 "$WS_DIR/build_sanitize.log" >&2
      die "sanitizer build failed (full log: $WS_DIR/build_sanitize.log)"
    }
  rm -rf "$b/test_results"
  log "gtests of tractor_coop_core, tractor_coop_can, tractor_coop_link under ASan + UBSan"
  local rc=0
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1" \
  UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    make -C "$b" -j1 run_tests_tractor_coop_core_gtest run_tests_tractor_coop_can_gtest \
      run_tests_tractor_coop_link_gtest > "$WS_DIR/run_tests_sanitize.log" 2>&1 || rc=$?
  echo "$rc" > "$b/run_tests.rc"
  [ "$rc" -eq 0 ] || { tail -n 40 "$WS_DIR/run_tests_sanitize.log" >&2; log "sanitized run_tests exited $rc (see $WS_DIR/run_tests_sanitize.log)"; }
  cd "$REPO_DIR"
  python3 "$REPO_DIR/scripts/lib/count_results.py" "$b/test_results"
}

# Makes the built workspace's packages, nodes and messages visible in this shell.
source_workspace() {
  set +u
  # shellcheck disable=SC1091
  source "$WS_DIR/devel/setup.bash"
  set -u
}

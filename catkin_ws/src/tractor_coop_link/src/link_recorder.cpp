// link_recorder: writes the link's LCM traffic into an LCM log file (lcm-logplayer reads it),
// receiving through the link's hardened udpm parser instead of liblcm (see docs/link.md).
//   link_recorder [--prefix TRACTOR_COOP] [--ids rt1,rt2] URL FILE
// Runs until SIGINT / SIGTERM; arguments of the form __name:=... (roslaunch) are ignored.
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tractor_coop_link/LinkLogRecorder.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

int usage(int rc) {
  std::cerr << "usage: link_recorder [--prefix TRACTOR_COOP] [--ids rt1,rt2] URL FILE\n";
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  std::string prefix = "TRACTOR_COOP", ids = "rt1,rt2";
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("__", 0) == 0 && arg.find(":=") != std::string::npos) continue;
    if ((arg == "--prefix" || arg == "--ids") && i + 1 < argc) {
      (arg == "--prefix" ? prefix : ids) = argv[++i];
    } else if (arg == "-h" || arg == "--help") {
      return usage(0);
    } else if (!arg.empty() && arg[0] == '-') {
      return usage(2);
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2) return usage(2);
  std::vector<std::string> id_list;
  std::stringstream ss(ids);
  for (std::string id; std::getline(ss, id, ',');) id_list.push_back(id);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    tractor_coop::LinkLogRecorder rec(positional[0], positional[1],
                                      tractor_coop::LinkLogRecorder::linkChannels(prefix, id_list));
    int since_flush = 0;
    while (!g_stop) {
      rec.poll(0.05);
      if (++since_flush >= 10) {
        rec.flush();
        since_flush = 0;
      }
    }
    rec.flush();
    const tractor_coop::DatagramCounters c = rec.counters();
    std::cerr << "link_recorder: " << rec.eventsWritten() << " events written to " << positional[1]
              << "; " << c.received << " datagrams received, " << c.droppedTotal() << " refused\n";
  } catch (const std::exception& e) {
    std::cerr << "link_recorder: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

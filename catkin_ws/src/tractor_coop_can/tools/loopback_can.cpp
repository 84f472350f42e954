// loopback_can: candump / cansend for the loopback CAN bus (the simulated bus has no kernel
// interface, so can-utils cannot reach it).
//   loopback_can dump <bus> [-n COUNT] [-d DIRECTORY]   candump -l lines on stdout (COUNT frames, or forever)
//   loopback_can send <bus> <frame>... [-d DIRECTORY]   frames as cansend writes them: 0CADF080#807DFD...
// `dump` prints "# listening on <bus>" on stderr once it has joined, so a script can wait for it;
// stdout stays a clean candump log (log2long, canplayer).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_can/CandumpLogger.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: loopback_can dump <bus> [-n COUNT] [-d DIRECTORY]\n"
               "       loopback_can send <bus> <id#data>... [-d DIRECTORY]\n");
  return 2;
}

std::string candumpName(const std::string& bus) {
  // candump interface names are [A-Za-z0-9_-], at most 15 characters.
  std::string name = bus.substr(0, 15);
  for (char& c : name) {
    if (c == '.') c = '_';
  }
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tractor_coop::can;
  if (argc < 3) return usage();
  const std::string command = argv[1];
  const std::string bus = argv[2];
  LoopbackOptions options;
  long count = -1;
  std::vector<std::string> frames;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-d" && i + 1 < argc) {
      options.directory = argv[++i];
    } else if (arg == "-n" && i + 1 < argc && command == "dump") {
      count = std::strtol(argv[++i], nullptr, 10);
      if (count <= 0) return usage();
    } else if (command == "send" && !arg.empty() && arg[0] != '-') {
      frames.push_back(arg);
    } else {
      return usage();
    }
  }
  try {
    if (command == "send") {
      if (frames.empty()) return usage();
      options.listen = false;  // injects only: not a member others send to
      LoopbackCanDriver driver(bus, options);
      driver.open();
      for (const auto& text : frames) driver.send(parseFrame(text));
      return 0;
    }
    if (command != "dump") return usage();
    LoopbackCanDriver driver(bus, options);
    driver.open();
    const std::string name = candumpName(bus);
    std::fprintf(stderr, "# listening on %s\n", bus.c_str());
    can_frame f{};
    for (long n = 0; count < 0 || n < count;) {
      if (!driver.receive(f, std::chrono::milliseconds(1000))) continue;
      std::printf("%s\n", formatCandumpLine(std::chrono::system_clock::now(), name, f).c_str());
      std::fflush(stdout);
      ++n;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loopback_can: %s\n", e.what());
    return 1;
  }
}

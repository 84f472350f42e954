// tractor_coop_keygen: writes a new pairing key (32 random bytes, mode 0600) for a tractor pair.
// Copy the same file to both tractor computers over a trusted channel.
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "tractor_coop_link/PairingKey.hpp"

int main(int argc, char** argv) {
  std::string path;
  bool force = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--force") {
      force = true;
    } else if (arg == "-h" || arg == "--help" || !path.empty()) {
      std::cerr << "usage: tractor_coop_keygen [--force] <key file>\n"
                   "writes 32 random bytes with mode 0600; --force replaces an existing file\n";
      return arg == "-h" || arg == "--help" ? 0 : 2;
    } else {
      path = arg;
    }
  }
  if (path.empty()) {
    std::cerr << "usage: tractor_coop_keygen [--force] <key file>\n";
    return 2;
  }
  try {
    tractor_coop::PairingKey::generate().writeFile(path, force);
    // Reading it back applies the same checks the link does at start-up.
    tractor_coop::PairingKey::fromFile(path);
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_keygen: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote pairing key " << path << " (32 bytes, mode 0600)\n";
  return 0;
}

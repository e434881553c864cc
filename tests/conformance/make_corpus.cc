// Writes the conformance corpus of tests/conformance/ from code:
//   make_conformance_corpus tests/conformance
// Run it only when the bytes the writer produces change on purpose (a change
// of the layout also bumps the format version, FORMAT.md). It leaves
// minimal_1_0.graspdb and minimal_1_1.graspdb alone: the minimal case as the
// format 1.0 and 1.1 writers wrote it, kept to show that this reader still
// reads those files.
#include <fstream>
#include <iostream>

#include "graspdb/schema/dump.h"
#include "schema/test_artifacts.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_conformance_corpus DIR\n";
    return 2;
  }
  const std::string dir = std::string(argv[1]) + "/";
  auto write = [&dir](const std::string& name, const std::vector<unsigned char>& b) {
    std::ofstream(dir + name, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), long(b.size()));
  };
  using namespace graspdb::testing;
  const std::vector<unsigned char> good = Serialize(MakeMinimalArtifact());
  write("minimal.graspdb", good);
  std::ofstream(dir + "minimal.txt") << graspdb::schema::DumpText(MakeMinimalArtifact());
  write("truncated.graspdb", std::vector<unsigned char>(good.begin(), good.begin() + long(good.size() / 2)));
  std::vector<unsigned char> flipped = good;
  flipped[good.size() - 20] ^= 0x04;
  write("bitflip.graspdb", flipped);
  std::vector<unsigned char> magic = good;
  magic[0] = 'G';
  write("bad_magic.graspdb", magic);
  std::vector<unsigned char> future = good;
  Put<uint16_t>(&future, kOffMajor, 2);
  Reseal(&future);
  write("future_major.graspdb", future);
  write("empty.graspdb", {});
  return 0;
}

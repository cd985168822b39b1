// libFuzzer target: the bag reader (replay/bag_reader.hpp, and with it the record parser,
// the index and the chunk decompressors of replay/internal/): the input is written to a file
// in /dev/shm, opened as a bag and every message read, as `pccbf replay` reads them.

#include <unistd.h>

#include <cstdio>
#include <string>

#include "common/error.hpp"
#include "replay/bag_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/dev/shm/pccbf-fuzz-" + std::to_string(::getpid()) + ".bag";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) __builtin_trap();
  std::fclose(file);
  try {
    const pccbf::replay::BagReader bag(path);
    // Without read-ahead: its second thread gives the same messages (tests/replay) and, under
    // ASan, costs most of each run.
    auto source = bag.Messages({}, 0, 0, /*read_ahead=*/false);
    pccbf::replay::RawMessage message;
    while (source->Next(&message)) {
      if (message.type == nullptr) __builtin_trap();
    }
  } catch (const pccbf::Error&) {
    // A file that is no readable bag: the expected answer.
  }
  return 0;
}

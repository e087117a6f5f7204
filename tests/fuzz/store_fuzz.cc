// libFuzzer target: the store reader. The input is written as DIR/sigel.db and read as report,
// export, status and resume read it: its meta notes, experiment, runs, statistics, individuals and
// checkpoints, each row against its checksum. Any input reads or gives InputError. Seeds: a store
// of schema 1 (tiny.db), one of schema 2 (v2.db) and copies of it with one bit flipped in a
// runs, generations and meta row.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "sigel/common/error.h"
#include "sigel/store/store.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("sigel-store-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(dir / (std::string("sigel.db") + suffix));
  std::ofstream(dir / "sigel.db", std::ios::binary)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const sigel::store::Store store = sigel::store::Store::Open(dir.string(), false);
    store.Experiment();
    for (const char* key : {"schema_version", "model_hash", "model_file_hash", "imports_hash"}) store.Meta(key);
    for (const sigel::store::RunRecord& run : store.Runs()) {
      store.Stats(run.run);
      store.Individuals(run.run);
      store.FindIndividual(run.run, 1);
      if (store.LatestCheckpoint(run.run)) store.PopulationAt(run.run, 0);
    }
  } catch (const sigel::InputError&) {
  }
  return 0;
}

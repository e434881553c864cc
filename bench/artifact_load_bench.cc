// Loading an artifact: read + full validation (every CRC and value), against
// reading the file into memory first and against skipping the checksums.
// The 1 MB artifact is the shipped tee compiled with a finer distance grid.
//   artifact_load_bench --benchmark_repetitions=20 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "graspdb/compiler/compile.h"
#include "graspdb/schema/reader.h"
#include "graspdb/schema/writer.h"

namespace {

using namespace graspdb;

const std::string& LargeArtifact() {
  static const std::string path = [] {
    compiler::CompileOptions o;
    o.name = "pipe_tee_fine";
    o.distance_grid.cells_on_longest_side = 96;
    o.surface_samples = 8192;
    compiler::CompileReport report;
    const Artifact a =
        compiler::CompileModel(std::string(GRASPDB_SOURCE_DIR) + "/models/objects/pipe_tee.obj",
                               std::string(GRASPDB_SOURCE_DIR) + "/models/grippers/parallel_jaw.json", o, &report);
    const std::string out = "/tmp/graspdb_bench_pipe_tee_fine.graspdb";
    std::string error;
    if (!schema::WriteArtifactFile(out, a, &error)) throw std::runtime_error(error);
    return out;
  }();
  return path;
}

const std::string kShipped = std::string(GRASPDB_SOURCE_DIR) + "/databases/pipe_tee.graspdb";

void LoadAndValidate(benchmark::State& state, const std::string& path) {
  size_t bytes = 0;
  for (auto _ : state) {
    std::shared_ptr<const schema::LoadedArtifact> a;
    const schema::LoadResult r = schema::LoadedArtifact::Open(path, {}, &a);
    if (!r) state.SkipWithError(r.message.c_str());
    bytes = a ? a->size_bytes() : 0;
    benchmark::DoNotOptimize(a);
  }
  state.counters["bytes"] = double(bytes);
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(bytes));
}

// For comparison: the file read through an istream iterator, byte by byte.
void ReadThenValidate(benchmark::State& state, const std::string& path) {
  for (auto _ : state) {
    std::ifstream in(path, std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    schema::ArtifactView view;
    const schema::LoadResult r = schema::ParseArtifact(bytes.data(), bytes.size(), {}, &view);
    if (!r) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(view);
  }
}

void LoadAndValidateWithoutChecksums(benchmark::State& state, const std::string& path) {
  schema::ReadOptions o;
  o.verify_checksums = false;
  for (auto _ : state) {
    std::shared_ptr<const schema::LoadedArtifact> a;
    const schema::LoadResult r = schema::LoadedArtifact::Open(path, o, &a);
    if (!r) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(a);
  }
}

double Percentile(const std::vector<double>& v, double q) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return s[std::min(s.size() - 1, size_t(q * double(s.size() - 1) + 0.5))];
}

void Register(const char* name, void (*fn)(benchmark::State&, const std::string&), const std::string& path) {
  benchmark::RegisterBenchmark(name, fn, path)
      ->Unit(benchmark::kMicrosecond)
      ->ComputeStatistics("p95", [](const std::vector<double>& v) { return Percentile(v, 0.95); })
      ->ComputeStatistics("p99", [](const std::vector<double>& v) { return Percentile(v, 0.99); });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const std::string large = LargeArtifact();
  Register("load+validate/1MB", LoadAndValidate, large);
  Register("istream+validate/1MB", ReadThenValidate, large);
  Register("load+validate_no_crc/1MB", LoadAndValidateWithoutChecksums, large);
  Register("load+validate/shipped_pipe_tee", LoadAndValidate, kShipped);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Shared by the catalogue benchmarks (catalog_bench, pick_latency_bench): a
// catalogue larger than the five shipped models. Beyond them it holds scaled
// variants of them (x0.6 ... x1.5), compiled at run time with graspc's
// library: parts of the same families in other sizes, as a real catalogue of
// pipe fittings would hold. A detection of a variant is a false positive.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "graspdb/compiler/catalog.h"
#include "graspdb/compiler/compile.h"
#include "graspdb/schema/writer.h"
#include "recognition_eval.h"

namespace graspdb::bench {

// The artifacts' paths: the shipped ones, then variants model by model,
// `count` in all, the variants written into a temporary directory that is
// removed with this object.
class CatalogVariants {
 public:
  CatalogVariants() = default;
  CatalogVariants(const CatalogVariants&) = delete;
  CatalogVariants& operator=(const CatalogVariants&) = delete;
  ~CatalogVariants() {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  // False with `error` when a variant cannot be compiled or written.
  bool Compile(const std::string& source_dir, int count, std::string* error) {
    const compiler::Catalog catalog = compiler::LoadCatalog(source_dir + "/models/objects/catalog.json");
    for (const std::string& name : ModelNames()) paths_.push_back(source_dir + "/databases/" + name + ".graspdb");
    char tmpl[] = "/tmp/graspdb_catalog_XXXXXX";
    if (count > int(paths_.size()) && !::mkdtemp(tmpl)) return *error = "cannot create a temporary directory", false;
    dir_ = count > int(paths_.size()) ? tmpl : "";
    const double factors[] = {0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4, 1.5};
    const auto start = std::chrono::steady_clock::now();
    for (double f : factors)
      for (const compiler::CatalogEntry& m : catalog.models) {
        if (int(paths_.size()) >= count) break;
        compiler::CompileOptions o = compiler::CatalogEntryOptions(m);
        o.mesh.scale *= f;
        char suffix[16];
        std::snprintf(suffix, sizeof suffix, "_x%.1f", f);
        o.name = m.name + suffix;
        compiler::CompileReport report;
        const Artifact a = compiler::CompileModel(m.mesh_path, catalog.gripper_path, o, &report);
        const std::string path = dir_ + "/" + o.name + ".graspdb";
        if (!schema::WriteArtifactFile(path, a, error)) return false;
        paths_.push_back(path);
      }
    compile_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return true;
  }

  const std::vector<std::string>& paths() const { return paths_; }
  int variants() const { return int(paths_.size()) - int(ModelNames().size()); }
  double compile_s() const { return compile_s_; }

 private:
  std::string dir_;
  std::vector<std::string> paths_;
  double compile_s_ = 0;
};

}  // namespace graspdb::bench

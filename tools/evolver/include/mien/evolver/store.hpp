// mien/evolver/store.hpp — the project store: one SQLite database per project. WAL
// journal, synchronous=FULL, and one transaction per rater reply: a reply is durable
// before the run goes on, so killing the process at any moment loses nothing
// acknowledged and a run can be resumed. Schema: docs/evolver.md, "Project store".
//
// Each kind of record is a class of its own, in its own header and source file, over the
// one connection (StoreBase, store_base.hpp); the records they take and give are in
// records.hpp and draft.hpp, each with one JSON form where it is kept as JSON:
//   SampleStore, SurrogateStore  face samples and trained surrogates   store_samples.*
//   RunStore      runs (RunRecord, RunResult), generations, replies    store_runs.*
//   DraftStore    the reply in the making (Draft)                      store_drafts.*
//   ExportStore   a bank export promised for a run (PendingExport)     store_exports.*
//   SettingStore  project settings                                     store_settings.*
//   ManualStore   hand-made animations (ManualAnimation)               store_manual.*
//   StudyStore    participant studies, answers, participants           store_studies.*
// Store opens the database (creating the schema) and is all of them.
#pragma once

#include <filesystem>

#include "mien/evolver/store_base.hpp"
#include "mien/evolver/store_drafts.hpp"
#include "mien/evolver/store_exports.hpp"
#include "mien/evolver/store_manual.hpp"
#include "mien/evolver/store_runs.hpp"
#include "mien/evolver/store_samples.hpp"
#include "mien/evolver/store_settings.hpp"
#include "mien/evolver/store_studies.hpp"

namespace mien::evolver {

class Store final : public SampleStore,
                    public SurrogateStore,
                    public RunStore,
                    public DraftStore,
                    public ExportStore,
                    public SettingStore,
                    public ManualStore,
                    public StudyStore {
 public:
  // Opens (creating if needed) the project database. Throws StoreError.
  explicit Store(const std::filesystem::path& path);
  ~Store();

 private:
  void exec(const char* sql);
};

}  // namespace mien::evolver

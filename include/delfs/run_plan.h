// SPDX-License-Identifier: GPL-3.0-or-later
/// \file run_plan.h
/// One run, one path (delfs::io): a `RunPlan` says what to read, how to refine and what to
/// write; `execute` carries it out and returns a `RunManifest` of what it did and wrote.
/// `delfs estimate`, Python's `delfs.estimate` / `Result.write` and `delfs-bench estimate`
/// are thin fronts on it, so the three cannot drift apart: the same plan gives the same
/// files, byte for byte.
///
///     delfs::RunPlan plan;
///     plan.input = "part.stl";
///     plan.read.merge_coplanar = true;
///     delfs::Result<delfs::RunManifest> m = delfs::execute(plan);
///     if (!m) { std::fprintf(stderr, "%s\n", delfs::format_error(m.error()).c_str()); ... }
///     for (const delfs::WrittenOutput& f : m->files) std::printf("%s\n", f.path.c_str());
///
/// Every output file is streamed to a temporary name in the output folder and renamed
/// into place when complete (outputs.h): a run killed at any moment leaves either the
/// previous complete file or the new complete one under each name, never a truncated one.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/outputs.h"
#include "delfs/plc.h"
#include "delfs/report.h"
#include "delfs/run.h"
#include "delfs/validate.h"

namespace delfs {

/// What a run reads, how it refines and what it writes. The defaults are the command
/// line's defaults (`delfs estimate --help` prints them from here).
struct RunPlan {
  /// The input file (2D Triangle .poly/.node; 3D TetGen .poly/.smesh, OFF, STL), read with
  /// `read`. Ignored when `plc2` or `plc3` is set.
  std::string input;
  /// Or a PLC already in memory: valid (validate() returned nothing; 3D: topology built).
  /// Not owned; it must outlive execute(). At most one of the two.
  const Plc2* plc2 = nullptr;
  const Plc3* plc3 = nullptr;
  /// NAME of the output files for a PLC in memory (a file's NAME is its stem).
  std::string name = "plc";

  ReadOptions read;
  // Refinement.
  Algorithm2d algorithm = Algorithm2d::kLfs;  ///< 2D: Algorithm 3 (lfs) or 1 (ruppert)
  bool force = false;                         ///< 2D: Algorithm 1 on acute input anyway
  Step2aSplit step2a = Step2aSplit::kFourths; ///< 3D
  std::size_t max_vertices = 20'000'000;      ///< vertex budget (exit 3 when reached)
  double time_limit_seconds = 0;              ///< refinement time budget; 0: none

  /// Write the output files (false: estimate only; the manifest lists no files).
  bool write = true;
  /// The output folder; empty: beside the input (as Triangle does), "." for a PLC in memory.
  std::string out_dir;
  OutputOptions outputs;
  /// Record the seconds of each phase in NAME.lfs.json (they differ run to run).
  bool timings = false;
  /// The command line recorded in NAME.lfs.json's "options" (fronts set it).
  std::string command_line;
  /// How many of the smallest estimates the manifest's summary holds (0: none); found
  /// without the oracle (report.h, smallest_estimates_2d/3d).
  std::size_t summary_spots = 5;
  /// Output files written at a time (they are independent; the bytes and the manifest's
  /// order do not depend on it).
  unsigned write_threads = 2;
  /// Keep the result in the manifest (Python). Otherwise the mesh and the result are freed
  /// part by part as the files are written.
  bool keep_result = false;
};

/// One option of the plan as the fronts spell it: the command line declares `--NAME`
/// (with '-' for '_') from this table and Python takes the keyword NAME, so that no option
/// list, help text or default is written twice. Defaults are RunPlan{}'s.
struct PlanOption {
  enum class Group { kRead, kRefine, kOutput };
  enum class Check { kNone, kPositive, kNonNegative };
  /// The field: a reference into a plan, by type; a choice is read and set as text.
  struct Choice {
    std::string (*get)(const RunPlan&);
    void (*set)(RunPlan&, const std::string&);
  };
  using Field = std::variant<bool& (*)(RunPlan&), std::size_t& (*)(RunPlan&),
                             double& (*)(RunPlan&), Choice>;
  const char* name;     ///< Python's keyword ("max_vertices"); the command line's --max-vertices
  const char* help;     ///< one line, for --help and Python's docstring
  Group group;
  int dimension;        ///< 0: both; 2 or 3: only that dimension's runs use it
  Field field;
  std::vector<std::string> choices = {};  ///< the values a Choice takes ("" allowed when listed)
  Check check = Check::kNone;
  /// Not null: the command line spells this flag `--no-NAME`, which turns it off (svg,
  /// vtu), with this help.
  const char* cli_negated = nullptr;
};

/// Every option of `delfs estimate`, in --help's order.
const std::vector<PlanOption>& plan_options();
/// The option named `name` (Python's spelling), or nullptr.
const PlanOption* find_plan_option(const std::string& name);
/// A choice option's value checked against its choices: "" when `value` is one of them,
/// else one sentence ("algorithm must be one of lfs, ruppert, not 'x'.").
std::string check_choice(const PlanOption& option, const std::string& value);

/// Sets option `name` (Python's spelling) of `plan` from text, as a command line gives it
/// ("true"/"false" or "" for a flag). "" on success, else one sentence saying what is wrong.
std::string set_plan_option(RunPlan& plan, const std::string& name, const std::string& value);

/// The `delfs estimate` command line that runs `plan` (for a front other than the command
/// line, recorded in NAME.lfs.json's "options"): the input, -o DIR when set, and every
/// option that differs from its default, from the table.
std::string plan_command_line(const RunPlan& plan);

/// What execute() is told while it runs. Both optional.
struct RunHooks {
  /// Progress of the refinement (about every 1024 insertions) and of writing.
  std::function<void(const Progress&)> progress;
  /// When it becomes true the run stops within a second, as a budget does: the partial
  /// result is written (atomically) and marked "cancelled" (RunStatus::kCancelled). When
  /// it becomes true while the outputs are written, the writing stops instead
  /// (RunManifest::write_stopped).
  const std::atomic<bool>* cancel = nullptr;
  /// Called once the input is read, before refinement, with what the reader accepted and
  /// did (so that a front can print warnings before a long run).
  std::function<void(const std::vector<InputWarning>&, const std::string& source)> warnings;
  /// A one-sentence notice about the run itself (Algorithm 1 forced on acute input).
  std::function<void(const std::string&)> notice;
};

/// One file execute() wrote.
struct WrittenOutput {
  std::string path;
  OutputKind kind = OutputKind::kMesh;
};

/// What a run did and wrote.
struct RunManifest {
  int dimension = 2;
  std::string input;      ///< the plan's input (or NAME for a PLC in memory)
  std::string base;       ///< DIR/NAME every output path starts with
  std::vector<InputWarning> warnings;
  std::string source;     ///< the file the warnings are about
  RunStatus status = RunStatus::kComplete;
  std::string stop_message;
  std::string stopped_in_step;
  // The input and the result, counted.
  std::size_t input_points = 0, segments = 0, faces = 0;
  std::size_t vertices = 0, subsegments = 0;
  double smallest_estimate = 0, largest_estimate = 0;  ///< N(q0) over the input points
  std::vector<StepRecord> steps;
  Planarity planarity;               ///< 3D
  std::vector<ThinSpot> thin_spots;  ///< the plan's summary_spots smallest estimates
  /// The thin spots that NAME.png and NAME.html number (the report's, ranked by lfs);
  /// empty when neither was written.
  std::vector<PictureSpot> picture_spots;
  /// With --sizing: the elements a quality mesher that follows h is expected to make in
  /// the domain (expected_elements_2d/3d); negative without sizing files.
  double expected_elements = -1;
  int first_id = 0;                  ///< the input's numbering base
  double seconds_read = 0, seconds_validate = 0, seconds_refine = 0, seconds_write = 0;
  /// Every file written, in order, NAME.lfs.json last.
  std::vector<WrittenOutput> files;
  /// Not empty when an output could not be written (one sentence; exit code 4): the files
  /// before it are listed in `files`, the one that failed was removed.
  std::string write_error;
  /// The cancel came while the outputs were being written (a cancel during refinement
  /// writes the partial result whole): the files in `files` were written, the others
  /// left as they were, with no temporary behind.
  bool write_stopped = false;
  /// With keep_result: the result (the one of its dimension) and the PLC as read from the
  /// plan's input file (a PLC given in memory is not copied).
  std::optional<Plc2> plc2;
  std::optional<Plc3> plc3;
  std::optional<Estimate2dResult> result_2d;
  std::optional<Estimate3dResult> result_3d;

  /// The count of files of one kind (per-face pictures, say).
  std::size_t count(OutputKind kind) const;
};

/// Reads (or takes) the input, refines it and writes the outputs the plan asks for.
/// Errors: every reader and validation error, and the estimate's (kNoPoints,
/// kAcuteInputAngle). A budget or a cancel is not an error: the manifest's status says.
Result<RunManifest> execute(const RunPlan& plan, const RunHooks& hooks = {});

/// The refinement options a plan runs with (execute uses them; so do the step APIs of the
/// fronts): algorithm, budgets, and in 3D what Algorithm 4 keeps for the plan's outputs
/// (outputs.h, request_output_data). Progress and cancel are left unset.
Estimate2dOptions estimate_options_2d(const RunPlan& plan);
Estimate3dOptions estimate_options_3d(const RunPlan& plan, const Plc3& plc);

/// What `plan` refuses of a PLC that read and validated, before anything is refined or
/// written: `--strict` with sizing files for a volume mesher of an OFF or STL surface that
/// does not close a volume (open_surface_error, load.h); nullopt otherwise (always in 2D).
/// execute() asks it, and so does a front that writes a result made earlier (Python's
/// Result.write, whose outputs may differ from the estimate's).
std::optional<Error> plan_refusal(const RunPlan& plan, const Plc2& plc);
std::optional<Error> plan_refusal(const RunPlan& plan, const Plc3& plc);

/// The outputs of a result already made (Python's Result.write): writes plan.outputs into
/// plan.out_dir as execute() would have, and fills `manifest.files` / `write_error`.
/// `manifest` carries the run's figures (status, seconds) recorded in NAME.lfs.json.
/// Once `stop` is true the writing stops within a piece of a file (manifest.write_stopped).
void write_outputs(const RunPlan& plan, const Plc2& plc, const Estimate2dResult& result,
                   RunManifest& manifest, const std::atomic<bool>* stop = nullptr);
void write_outputs(const RunPlan& plan, const Plc3& plc, const Estimate3dResult& result,
                   RunManifest& manifest, const std::atomic<bool>* stop = nullptr);

/// The plan as recorded in NAME.lfs.json ("plan"): read options, refinement options and
/// outputs, as JSON text; `plan_from_json` reads it back (`delfs report` reads the input
/// again exactly as the run did).
std::string plan_json(const RunPlan& plan);
Result<RunPlan> plan_from_json(const std::string& json_text, const std::string& source);

}  // namespace delfs

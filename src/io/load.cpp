// SPDX-License-Identifier: GPL-3.0-or-later
// The front door (load.h): read, merge coplanar faces, validate. The readers build the 3D
// topology themselves, and merge_coplanar_faces rebuilds it, so a PLC returned here meets
// validate()'s and estimate_3d()'s precondition.
#include "delfs/load.h"

#include "core/clock.h"
#include "delfs/validate.h"

namespace delfs {
namespace {

Read3Options reader_options_3d(const ReadOptions& options) {
  Read3Options read;
  read.limits = options.limits;
  read.stl_weld_tolerance = options.stl_weld_tolerance;
  read.strict = options.strict;
  return read;
}

}  // namespace

Result<Plc2> load_plc2(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  auto t = Clock::now();
  Read2Options read;
  read.limits = options.limits;
  read.strict = options.strict;
  Result<Plc2> plc = read_plc2(path, read);
  if (!plc) return plc;
  if (times) times->seconds_read = seconds_since(t);
  t = Clock::now();
  if (auto e = validate(*plc)) return *e;
  if (times) times->seconds_validate = seconds_since(t);
  return plc;
}

Result<Plc3> load_plc3(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  auto t = Clock::now();
  Result<Plc3> plc = read_plc3(path, reader_options_3d(options));
  if (!plc) return plc;
  // Merging and validation use the same planarity tolerance (docs/ALGORITHMS.md §7).
  const ValidateOptions validate_options{options.planarity_tolerance};
  if (options.merge_coplanar) merge_coplanar_faces(*plc, validate_options);
  if (times) times->seconds_read = seconds_since(t);
  t = Clock::now();
  if (auto e = validate(*plc, validate_options)) return *e;
  if (times) times->seconds_validate = seconds_since(t);
  return plc;
}

Result<AnyPlc> load_plc(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  Result<InputDimension> dim = detect_dimension(path);
  if (!dim) return dim.error();
  if (*dim == InputDimension::k3) {
    Result<Plc3> plc = load_plc3(path, options, times);
    if (!plc) return plc.error();
    return AnyPlc(std::move(*plc));
  }
  Result<Plc2> plc = load_plc2(path, options, times);
  if (!plc) return plc.error();
  return AnyPlc(std::move(*plc));
}

}  // namespace delfs

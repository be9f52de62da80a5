// SPDX-License-Identifier: GPL-3.0-or-later
/// \file delfs.h
/// Everything of delfs in one include (docs/cpp.md, "Using delfs from C++"): the PLC model and
/// its validation, Algorithms 1, 3 (2D) and 4 (3D), the brute-force oracle and the theorem
/// checks, the thin-feature report, the sizing function (delfs::core), and the readers, the
/// front door load_plc2/load_plc3, the output files and writers (delfs::io).
#pragma once

#include "delfs/algorithm4.h"
#include "delfs/check.h"
#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/ids.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/oracle.h"
#include "delfs/outputs.h"
#include "delfs/plc.h"
#include "delfs/refinement_2d.h"
#include "delfs/report.h"
#include "delfs/run.h"
#include "delfs/sizing.h"
#include "delfs/validate.h"
#include "delfs/version.h"
#include "delfs/write.h"

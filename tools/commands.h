// The subcommands of the mstamp executable: one source file each.
#pragma once

#include "tools/args.h"

namespace mstamp::tools {

/// A subcommand: its name, a one-line summary, its help text, and the flags that take no value.
struct Command {
    const char* name;
    const char* summary;
    const char* help;
    std::set<std::string> flags;
    int (*run)(Args& args);
};

int run_cluster(Args& args);
extern const char* const kClusterHelp;

int run_info(Args& args);
extern const char* const kInfoHelp;
int run_pose(Args& args);
extern const char* const kPoseHelp;
int run_make_brushes(Args& args);
extern const char* const kMakeBrushesHelp;
int run_diff(Args& args);
extern const char* const kDiffHelp;

int run_render(Args& args);
extern const char* const kRenderHelp;
int run_prepare(Args& args);
extern const char* const kPrepareHelp;

int run_simulate(Args& args);
int run_stamps(Args& args);
extern const char* const kStampsHelp;
extern const char* const kSimulateHelp;
int run_turntable(Args& args);
extern const char* const kTurntableHelp;

int run_report(Args& args);
extern const char* const kReportHelp;

int run_export(Args& args);
extern const char* const kExportHelp;

int run_farm(Args& args);
extern const char* const kFarmHelp;

}  // namespace mstamp::tools

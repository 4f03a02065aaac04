// The mstamp command line: dispatches to one subcommand, maps errors to exit codes.
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "core/error.h"
#include "tools/commands.h"

namespace {

using mstamp::tools::Command;

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        {"simulate",
         "run a demo cloth or fluid simulation to a PLY sequence",
         mstamp::tools::kSimulateHelp,
         {},
         mstamp::tools::run_simulate},
        {"info",
         "describe an animation, asset, image or tracks file",
         mstamp::tools::kInfoHelp,
         {},
         mstamp::tools::run_info},
        {"cluster",
         "cluster a point or mesh sequence into tracks",
         mstamp::tools::kClusterHelp,
         {},
         mstamp::tools::run_cluster},
        {"stamps",
         "run the motion shaders over cluster tracks into stamps.json",
         mstamp::tools::kStampsHelp,
         {},
         mstamp::tools::run_stamps},
        {"prepare",
         "cluster and shade a scene once into a cache that frames render from",
         mstamp::tools::kPrepareHelp,
         {},
         mstamp::tools::run_prepare},
        {"render",
         "render a scene's frames to an EXR sequence",
         mstamp::tools::kRenderHelp,
         {"resume"},
         mstamp::tools::run_render},
        {"pose",
         "write one posed brush mesh (PLY/OBJ) for inspection",
         mstamp::tools::kPoseHelp,
         {},
         mstamp::tools::run_pose},
        {"make-brushes",
         "write the shipped glTF brushes (fish, butterfly, bird)",
         mstamp::tools::kMakeBrushesHelp,
         {},
         mstamp::tools::run_make_brushes},
        {"diff",
         "compare two images (FLIP, RMSE, PSNR); exit 1 over --max",
         mstamp::tools::kDiffHelp,
         {},
         mstamp::tools::run_diff},
        {"turntable",
         "render a lookdev turntable of a brush (glTF) to an EXR sequence",
         mstamp::tools::kTurntableHelp,
         {},
         mstamp::tools::run_turntable},
        {"report",
         "print a shot's coherence figures per layer (cluster lives, births, pops)",
         mstamp::tools::kReportHelp,
         {"json"},
         mstamp::tools::run_report},
        {"export",
         "write a scene's stamps as an animated glTF scene or per-frame PLY/OBJ geometry",
         mstamp::tools::kExportHelp,
         {},
         mstamp::tools::run_export},
        {"farm",
         "render a shot on a Slurm cluster (submit, status)",
         mstamp::tools::kFarmHelp,
         {"dry-run"},
         mstamp::tools::run_farm},
    };
    return table;
}

void print_usage() {
    std::printf("mstamp: programmable animation texturing with motion stamps\n\nusage: mstamp COMMAND [ARGS] "
                "[--threads N] [--help]\n\ncommands:\n");
    for (const Command& c : commands()) std::printf("  %-13s %s\n", c.name, c.summary);
    std::printf("\nExit codes: 0 success, 1 a check failed, 2 bad input or usage, 3 internal error.\n");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
        print_usage();
        return argc < 2 ? 2 : 0;
    }
    const std::string name = argv[1];
    const Command* command = nullptr;
    for (const Command& c : commands())
        if (name == c.name) command = &c;
    if (!command) {
        std::fprintf(stderr, "mstamp: unknown command '%s' (see mstamp --help)\n", name.c_str());
        return 2;
    }
    std::vector<std::string> rest(argv + 2, argv + argc);
    for (const std::string& a : rest)
        if (a == "--help" || a == "-h") {
            std::printf("%s", command->help);
            return 0;
        }
    try {
        std::set<std::string> flags = command->flags;
        mstamp::tools::Args args(name, rest, flags);
        std::unique_ptr<tbb::global_control> threads;
        const int n = args.integer("threads", 0);
        if (n < 0) args.fail("--threads must be >= 1");
        if (n > 0) threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(n));
        return command->run(args);
    } catch (const mstamp::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "mstamp %s: out of memory\n", name.c_str());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mstamp %s: internal error: %s\n", name.c_str(), e.what());
        return 3;
    }
}

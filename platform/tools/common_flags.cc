// Flags that several subcommands share (gflags' flags are global, so each
// is defined once here; Command::shared_flags says who accepts which).
#include <gflags/gflags.h>

DEFINE_string(plugins, "",
              "Comma-separated plugin libraries to load besides the bundled "
              "ones");
DEFINE_string(python, "",
              "Comma-separated Python controller classes to load, each "
              "module:Class or path/file.py:Class (their episodes run in "
              "worker processes unless --noisolate)");
DEFINE_string(urdf, "",
              "Comma-separated URDF files or folders of them: each file "
              "becomes the robot model named after it (my_arm.urdf: "
              "--robot=my_arm), beside the bundled ones");
DEFINE_string(package_path, "",
              "Colon-separated folders in which package://NAME/... paths of "
              "robot descriptions are found (each holds NAME/); default: "
              "ROS_PACKAGE_PATH");
DEFINE_string(format, "",
              "Output format (plugins: text|json; generate: binary|text; "
              "export: csv|json)");
DEFINE_string(out, "", "Output file or folder");
DEFINE_bool(force, false, "Replace an existing output");
DEFINE_int32(jobs, 0, "Worker threads, 0 to 256 (0: one per core)");
DEFINE_bool(isolate, false,
            "Run each episode in a worker process, so a plugin that crashes "
            "or hangs fails only its episode (CRASHED or TIMEOUT); default: "
            "on when --plugins names libraries");
DEFINE_string(episode_timeout, "60s",
              "Wall-clock limit per episode with --isolate (e.g. 60s, 500ms, "
              "2m; 1ms to 1000000s); an episode over it is killed and stored "
              "as TIMEOUT. It also bounds each --python import");
DEFINE_string(experiment, "",
              "Experiment file (text format; leaderboard: comma-separated, "
              "one track each, default the bundled table1 and paper "
              "experiments)");
DEFINE_string(scenarios, "",
              "Scenario file or folder to re-simulate traced episodes from "
              "(default: the bundled folder named after the result's "
              "experiment, else the paper's)");

// The world a single configuration runs in (run, falsify).
DEFINE_string(scenario, "",
              "Scenario file or folder (default: the bundled smoke set)");
DEFINE_string(robot, "ball3d", "Robot model plugin");
DEFINE_string(controller, "none", "Controller plugin");
DEFINE_string(estimation, "kalman",
              "What controllers see: kalman (estimates, the paper) or "
              "ground_truth (the original benchmark)");
DEFINE_string(frame_timing, "causal",
              "Loop order: causal (the controller sees the human of its own "
              "frame, the paper) or bis_lookahead (of the frame before, the "
              "original benchmark)");
DEFINE_string(safety_score, "bis",
              "Safety score: bis (approaching frames) or paper");
DEFINE_string(human, "passive",
              "Human: passive (replays its recording), interactive (its "
              "policy kept safe by SSA) or adversarial (its policy's command "
              "within the plausibility envelope, no avoidance)");
DEFINE_string(human_policy, "",
              "Agent plugin of the humans that act (default heuristic_human); "
              "its parameters by --human_param name=value (repeatable)");
DEFINE_uint64(seed, 1,
              "Seed (generate: of the set, each scenario derives its own; "
              "falsify: of the searches, each search derives its own)");
DEFINE_string(shard, "",
              "Run only part i of N (i/N, 0 <= i < N: every N-th episode, or "
              "falsify: search, from the i-th) and write a partial result; "
              "bis merge (falsify: --join) joins the N parts");

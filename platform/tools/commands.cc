#include "command.h"

namespace bis::tools {

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"plugins", "list the loaded plugins with their parameters",
       "bis plugins [--format=text|json] [--plugins=lib.so,...]",
       "tools/cmd_plugins.cc", "plugins,urdf,package_path,python,format",
       &run_plugins},
      {"run", "run one robot model with one controller on scenarios",
       "bis run --scenario=FILE|DIR --robot=NAME --controller=NAME "
       "[--param name=value ...] [--disturbance name=value ...] "
       "[--human=passive|interactive|adversarial "
       "[--human_policy=NAME --human_param name=value ...]] [--trace] "
       "[--out=FILE]",
       "tools/cmd_run.cc",
       "plugins,urdf,package_path,python,out,force,jobs,isolate,episode_"
       "timeout,scenario,robot,controller,estimation,safety_score,human,"
       "human_policy,frame_timing",
       &run_run},
      {"generate",
       "generate a scenario set (goals, obstacles and the humans' motion)",
       "bis generate --count=N --seconds=S --fps=F --seed=K [--humans=N] "
       "[--obstacles=M] --out=DIR",
       "tools/cmd_generate.cc", "plugins,urdf,package_path,out,format,seed",
       &run_generate},
      {"import-original",
       "convert the original benchmark's recorded scenarios (data_K.json)",
       "bis import-original DIR --out=OUTDIR [--force]",
       "tools/cmd_import_original.cc", "out,force", &run_import_original},
      {"sweep", "run every configuration of an experiment on all cores",
       "bis sweep --experiment=FILE --out=FILE.binpb [--jobs=N] [--force] "
       "[--resume] [--shard=i/N] [--isolate] [--episode_timeout=60s]; "
       "mpirun -np N bis sweep ... in a build with BIS_WITH_MPI",
       "tools/cmd_sweep.cc",
       "plugins,urdf,package_path,python,out,force,jobs,experiment,isolate,"
       "episode_timeout,shard",
       &run_sweep},
      {"falsify",
       "search for a plausible human that makes a configuration collide",
       "bis falsify (--robot=NAME --controller=NAME [--param name=value ...] "
       "[--disturbance name=value ...] "
       "[--scenario=FILE|DIR] | --experiment=FILE | --track=RESULT) "
       "--out=DIR [--space=path|attacker] [--optimizer=cmaes|random] "
       "[--budget=N] [--seed=K] "
       "[--max_deviation=M] [--objective=distance|deviation] [--jobs=N] "
       "[--shard=i/N]; bis falsify --join=DIR,DIR,... --out=DIR",
       "tools/cmd_falsify.cc",
       "plugins,urdf,package_path,python,out,force,jobs,experiment,scenario,"
       "robot,controller,estimation,safety_score,human,human_policy,seed,"
       "shard,frame_timing",
       &run_falsify},
      {"certify",
       "is a method's constraint feasible wherever it is enforced, against "
       "every human in a bound?",
       "bis certify --robot=NAME --controller=NAME [--param name=value ...] "
       "[--robot_param name=value ...] [--scenario=FILE|DIR] --out=DIR "
       "[--samples=N] [--seed=K] [--delta=D] [--human_speed=V] "
       "[--human_acceleration=A] [--max_distance=M] [--bound_search=both] "
       "[--kernel=FILE]; bis certify "
       "--experiment=FILE --out=DIR",
       "tools/cmd_certify.cc",
       "plugins,urdf,package_path,python,out,force,experiment,scenario,robot,"
       "controller,seed",
       &run_certify},
      {"kernel",
       "the viable set of a planar double integrator against a kinematic "
       "human (Hamilton-Jacobi ground truth)",
       "bis kernel --robot=ball2d [--robot_param name=value ...] "
       "[--scenario=FILE] --out=FILE [--points=41] [--step=0.1] "
       "[--horizon=3] [--extent=6] [--human_speed=2] [--jobs=N]",
       "tools/cmd_kernel.cc", "plugins,out,force,jobs,scenario,robot",
       &run_kernel},
      {"merge", "join the partial results of bis sweep --shard i/N",
       "bis merge SHARD.binpb... --out=FILE.binpb [--force]",
       "tools/cmd_merge.cc", "out,force", &run_merge},
      {"leaderboard",
       "the paper's hybrid-score table, track by track, with uncertainty",
       "bis leaderboard [--tracks=all|NAME,...] [--experiment=FILE,...] "
       "[--results=DIR|FILE] "
       "[--contender=FILE.experiment] [--contender_results=FILE,...] "
       "[--markdown=FILE] [--report=FILE|none] [--resamples=N] [--splits=N] "
       "[--jobs=N] [--python=FILE.py:Class,...] [--force]",
       "tools/cmd_leaderboard.cc",
       "plugins,urdf,package_path,python,force,jobs,experiment",
       &run_leaderboard},
      {"report", "an offline HTML page with the paper's figures for a result",
       "bis report RESULT --out=DIR [--scenarios=DIR] [--trace_robot=NAME] "
       "[--trace_methods=a,b] [--trace_scenario=NAME] [--force]",
       "tools/cmd_report.cc",
       "plugins,urdf,package_path,python,out,force,scenarios", &run_report},
      {"replay", "an animated offline HTML view of one episode",
       "bis replay RESULT --episode=K|SCENARIO [--configuration=N|ID] "
       "--out=FILE.html [--scenarios=DIR] [--force]",
       "tools/cmd_replay.cc",
       "plugins,urdf,package_path,python,out,force,scenarios", &run_replay},
      {"frontier",
       "trade-off points, frontiers, hybrid scores and areas of a result",
       "bis frontier RESULT [--format=text|json]", "tools/cmd_frontier.cc",
       "format", &run_frontier},
      {"diff", "compare two result files, ignoring provenance and timing",
       "bis diff A B [--rtol=R] [--atol=A] [--metrics=name,...]",
       "tools/cmd_diff.cc", "", &run_diff},
      {"export",
       "write a result file's tables (episodes, means, intervals, "
       "method statistics) as CSV or JSON",
       "bis export RESULT [--format=csv|json] "
       "[--table=episodes|aggregates|intervals|methods] "
       "[--out=FILE] [--force]",
       "tools/cmd_export.cc", "format,out,force", &run_export},
  };
  return list;
}

}  // namespace bis::tools

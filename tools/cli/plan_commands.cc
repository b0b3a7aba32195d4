// The subcommands on tasks and single motions: plan, demo, generate, check-model, simulate and
// render (their work is in commands.cc).
#include <iostream>
#include <memory>

#include "core/world_io.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/cli/commands.h"
#include "tools/cli/subcommand.h"

namespace stylecost {

Subcommand AddPlan(CLI::App* app) {
  auto plan = std::make_shared<PlanArgs>();
  auto* p = app->add_subcommand("plan", "Plan task instances and write trajectories as JSON");
  p->add_option("task", plan->task, "Task name (carry, place, handover) or task file")->required();
  p->add_option("--instance", plan->instance, "Instance name (default: all)");
  p->add_option(
      "--robot", plan->robot,
      "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default jaco7");
  p->add_option("--cost", plan->costs,
                "Cost to minimize: ssd, or learned cost files blended as FILE.json[:WEIGHT] "
                "(repeat the flag: --cost happy.json:0.7 --cost hesitant.json:0.3; weight 1 "
                "when left out), each beside --lambda times SSD; or a blend file BLEND.yaml "
                "(tools/studio/README.md)");
  p->add_option("--lambda", plan->lambda,
                "Weight of SSD beside a style cost (a blend file's own lambda wins)")
      ->check(RuleCheck(Rule::NonNegative()));
  p->add_option("--T", plan->T, "Waypoints (default: the task's)")->check(CLI::Range(3, 1000));
  p->add_option("--duration", plan->duration, "Seconds (default: the task's)")
      ->check(CLI::Range(1e-3, 600.0));
  p->add_option("-o,--out", plan->out, "Output .json (one instance) or directory");
  p->add_option("--seed", plan->seed, "Seed for inverse kinematics restarts");
  p->add_flag("-q,--quiet", plan->quiet, "Print only the summary table");
  AddPlannerOptions(p, &plan->planner);
  return {p, [plan] { return RunPlan(*plan) == 0 ? 0 : 1; }};
}

Subcommand AddDemo(CLI::App* app) {
  auto demo = std::make_shared<DemoArgs>();
  auto* d = app->add_subcommand("demo",
                                "Plan every instance of every shipped task with the SSD cost, "
                                "execute each in MuJoCo and render the held-out ones");
  d->add_option("-o,--out", demo->out, "Output directory");
  d->add_option(
      "--robot", demo->robot,
      "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default jaco7");
  d->add_option("--video", demo->video, "Which executions to render: none, held_out, all")
      ->check(CLI::IsMember({"none", "held_out", "all"}));
  AddPlannerOptions(d, &demo->planner);
  return {d, [demo] { return RunDemo(*demo) == 0 ? 0 : 1; }};
}

Subcommand AddGenerate(CLI::App* app) {
  struct Args {
    std::string task, out, robot;
    int count = 10;
    uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  auto* g = app->add_subcommand("generate", "Generate random instances of a task into a task file");
  g->add_option("task", a->task, "Task name or file")->required();
  g->add_option("-n,--count", a->count, "Number of instances")->check(CLI::Range(1, 100000));
  g->add_option("--seed", a->seed, "Random seed");
  g->add_option(
      "--robot", a->robot,
      "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default jaco7");
  g->add_option("-o,--out", a->out, "Output task file (.yaml)")->required();
  return {g, [a] {
            Task task = LoadTask(ResolveTaskPath(a->task));
            const auto model = LoadScene(task.scene_path, a->robot);
            const auto inst = GenerateInstances(task, model->world(), a->count, a->seed);
            if (!model->robot_spec().name.empty()) task.robot = model->robot_spec().name;
            WriteTaskFile(a->out, task, inst, model->world().robot.joint_names);
            std::cout << "wrote " << inst.size() << " instances of " << task.name << " (seed "
                      << a->seed << ") to " << a->out << "\n";
            return 0;
          }};
}

Subcommand AddCheckModel(CLI::App* app) {
  struct Args {
    std::string path, save_world, robot;
  };
  auto a = std::make_shared<Args>();
  auto* c = app->add_subcommand(
      "check-model",
      "Load a scene (with a robot) and describe the arm: joints, limits, end effector, collision "
      "shapes and their kinds, motors, obstacles, and what is missing");
  c->add_option("model", a->path, "MJCF file or scene name")->required();
  c->add_option("--robot", a->robot,
                "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default "
                "jaco7");
  c->add_option("--save-world", a->save_world,
                "Write its collision world (stylecost.world JSON, for MuJoCo-free use) to FILE");
  return {c, [a] {
            std::string path = a->path;
            if (path.find(".xml") == std::string::npos)
              path = DefaultAssetsDir() + "/scenes/" + path + "/scene.xml";
            const auto model = LoadScene(path, a->robot);
            const CollisionWorld& w = model->world();
            if (!a->save_world.empty()) {
              WriteWorldFile(a->save_world, w);
              std::cout << "wrote " << a->save_world << "\n";
            }
            std::cout << path << ": " << w.robot.dof() << " joints, " << w.robot.shapes.size()
                      << " arm shapes, " << w.obstacles.size() << " obstacles, " << w.pairs.size()
                      << " checked pairs\n";
            const RobotSpec& rs = model->robot_spec();
            if (rs.name.empty())
              std::cout << "robot: the scene's own arm\n";
            else
              std::cout << "robot: " << rs.name << " (" << rs.file << "; model " << rs.model
                        << ", fnv1a " << RobotHash(rs) << ")\n";
            for (int j = 0; j < w.robot.dof(); ++j)
              std::cout << "  " << w.robot.joint_names[j] << " [" << w.robot.lower[j] << ", "
                        << w.robot.upper[j] << "] rad, home " << w.robot.home[j] << "\n";
            const Eigen::Vector3d ee = w.robot.ee_in_body.translation();
            std::cout << "end effector: on body " << w.robot.bodies[w.robot.ee_body].name << " at ("
                      << ee.transpose() << ") m in its frame; base at ("
                      << w.robot.base_position.transpose() << ") m\n";
            // "convex, 12 vertices" for a mesh's hull.
            auto kind = [](const Shape& s) {
              std::string k = ShapeTypeName(s.type);
              if (s.hull) k += ", " + std::to_string(s.hull->vertices.size()) + " vertices";
              return k;
            };
            for (const Shape& s : w.robot.shapes)
              std::cout << "  arm shape " << s.name << " (" << kind(s) << ", body " << s.body_name
                        << ")\n";
            for (const auto& o : w.obstacles)
              std::cout << "  obstacle " << o.name << " (" << kind(o) << ")\n";
            const std::vector<std::string> unmotored = model->JointsWithoutMotor();
            for (const std::string& j : unmotored)
              std::cout << "missing: a motor on joint " << j
                        << " (execution needs one; give torque_limits in the robot file)\n";
            if (w.robot.shapes.empty())
              std::cout << "missing: collision shapes on the arm (planning cannot avoid "
                           "obstacles)\n";
            return 0;
          }};
}

Subcommand AddSimulate(CLI::App* app) {
  auto sim = std::make_shared<SimulateArgs>();
  auto* s = app->add_subcommand("simulate", "Execute a trajectory in MuJoCo with PD tracking");
  s->add_option("trajectory", sim->trajectory, "Trajectory file (.json)")->required();
  s->add_option("-o,--out", sim->out, "Write the tracked motion here (.json)");
  s->add_option("--model", sim->model, "MJCF model (default: the trajectory's scene)");
  s->add_option("--robot", sim->robot, "Robot (default: the trajectory's)");
  s->add_option("--hold", sim->tracking.hold_s,
                "Keep tracking the goal this long after the end (s)")
      ->check(RuleCheck(Rule::NonNegative()));
  s->add_option("--bandwidth", sim->tracking.frequency_hz, "PD bandwidth (Hz)")
      ->check(RuleCheck(Rule::Positive()));
  return {s, [sim] { return RunSimulate(*sim); }};
}

Subcommand AddRender(CLI::App* app) {
  auto ren = std::make_shared<RenderArgs>();
  auto* r = app->add_subcommand(
      "render", "Simulate a trajectory in MuJoCo and render it to a video (.mp4, .webm) or a PNG");
  r->add_option("trajectory", ren->trajectory, "Trajectory file (.json)")->required();
  r->add_option("-o,--out", ren->out, "Output .mp4 (H.264), .webm (VP9) or .png (one frame)")
      ->required();
  r->add_option("--side-by-side", ren->other, "Second trajectory: a query clip, A left, B right");
  r->add_option("--model", ren->model, "MJCF model (default: the trajectory's scene)");
  r->add_option("--robot", ren->robot, "Robot (default: the trajectory's)");
  r->add_option("--preset", ren->preset, "fast (labeling) or study (full quality)")
      ->check(CLI::IsMember({"fast", "study"}));
  r->add_option("--width", ren->clip.width, "Width of one panel (pixels)")
      ->check(CLI::Range(16, 4096));
  r->add_option("--height", ren->clip.height, "Height (pixels)")->check(CLI::Range(16, 4096));
  r->add_option("--fps", ren->clip.fps, "Frames per second")->check(CLI::Range(1.0, 240.0));
  r->add_option("--camera", ren->clip.camera, "Camera of the scene (front, side)");
  r->add_flag("--overlay-path", ren->clip.overlay_path, "Draw the end-effector path");
  r->add_option("--hold", ren->hold_s, "Seconds the final pose is shown")
      ->check(CLI::Range(0.0, 60.0));
  r->add_option("--frame", ren->frame, "For .png: the frame to write (default: mid-motion)")
      ->check(RuleCheck(Rule::NonNegative()));
  r->add_flag("-q,--quiet", ren->quiet, "No progress");
  return {r, [ren] { return RunRender(*ren); }};
}

}  // namespace stylecost

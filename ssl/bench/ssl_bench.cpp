// Google Benchmark of the gateway's per-message work, without sockets or a bus: what one
// vision frame or one RobotControl costs in CPU (docs/ssl_protocols.md, "Performance").

#include <benchmark/benchmark.h>

#include "lcm_convert.hpp"
#include "navbench/ssl/robot_control.hpp"
#include "navbench/ssl/vision_in.hpp"
#include "navbench/ssl/vision_out.hpp"
#include "ssl_vision_wrapper.pb.h"

namespace {

using namespace navbench;
using namespace navbench::ssl;

// 11 robots a side (division A) and a ball: the largest frame of a game.
VisionFrame bigFrame() {
  VisionFrame frame;
  frame.sent_utime = 1000000;
  frame.capture_utime = 965000;
  for (int team = 0; team < 2; ++team) {
    for (int id = 0; id < 11; ++id) {
      frame.robots.push_back({team == 0 ? Team::kBlue : Team::kYellow, id,
                              Vec2(-5.0 + id, team == 0 ? -1.0 : 1.0), 0.1 * id, 1.0});
    }
  }
  frame.balls.push_back({Vec2(0.3, 0.2), 0.0, 1.0});
  return frame;
}

void BM_ServeVisionFrame(benchmark::State& state) {
  const nbmsg::vision_frame_t msg = lcm_convert::visionMessage(bigFrame());
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  DetectionEncoder encoder(DetectionEncoding{}, FieldGeometry::divisionA());
  for (auto _ : state) {
    nbmsg::vision_frame_t in;
    in.decode(bytes.data(), 0, static_cast<int>(bytes.size()));  // LCM in
    const VisionFrame frame = lcm_convert::visionFrame(in);
    benchmark::DoNotOptimize(encoder.detectionPacket(frame, 0.0).SerializeAsString());  // SSL out
  }
}
BENCHMARK(BM_ServeVisionFrame);

void BM_ServeRobotControl(benchmark::State& state) {
  Scene scene;
  scene.update(bigFrame());
  const RobotControlTranslator translator(ServeConfig{}, FieldGeometry::divisionA());
  sslproto::RobotControl control;
  for (int id = 0; id < 11; ++id) {
    auto* c = control.add_robot_commands();
    c->set_id(static_cast<std::uint32_t>(id));
    auto* l = c->mutable_move_command()->mutable_local_velocity();
    l->set_forward(1.0F);
    l->set_left(0.5F);
    l->set_angular(0.1F);
  }
  const std::string bytes = control.SerializeAsString();
  for (auto _ : state) {
    const ControlResult r = translator.translate(Team::kBlue, bytes.data(), bytes.size(), scene);
    const nbmsg::team_commands_t msg = lcm_convert::commandsMessage(r.commands, 0, 0);
    std::vector<std::uint8_t> out(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(out.data(), 0, static_cast<int>(out.size()));   // LCM out
    benchmark::DoNotOptimize(r.response.SerializeAsString());  // the answer
  }
}
BENCHMARK(BM_ServeRobotControl);

void BM_ClientVisionPacket(benchmark::State& state) {
  DetectionEncoder encoder(DetectionEncoding{}, FieldGeometry::divisionA());
  const std::string bytes = encoder.detectionPacket(bigFrame(), 0.0).SerializeAsString();
  CameraMerger merger(CameraMergeConfig{});
  std::int64_t t = 1000000;
  for (auto _ : state) {
    sslproto::SSL_WrapperPacket packet;
    packet.ParseFromString(bytes);  // SSL in
    std::vector<Problem> problems;
    auto camera = readDetection(packet.detection(), t += 16667, TimeBaseConfig{}, problems);
    for (const VisionFrame& frame : merger.add(std::move(*camera))) {
      const nbmsg::vision_frame_t msg = lcm_convert::visionMessage(frame);
      std::vector<std::uint8_t> out(static_cast<std::size_t>(msg.getEncodedSize()));
      msg.encode(out.data(), 0, static_cast<int>(out.size()));  // LCM out
      benchmark::DoNotOptimize(out);
    }
  }
}
BENCHMARK(BM_ClientVisionPacket);

}  // namespace

BENCHMARK_MAIN();

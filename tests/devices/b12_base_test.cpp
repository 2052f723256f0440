#include "dqlcs/devices/b12_base.hpp"

#include "dqlcs/core/sensor_packet.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace dqlcs;
using namespace dqlcs::devices;

TEST_CASE("B12: the command language of Table 5.1", "[devices]") {
  B12Base b(B12Def{}, Pose{}, SimTime{});
  CHECK(b.execute("TV 00DC", SimTime{}) == B12Base::Result::ok);
  CHECK(b.translation_velocity() == Approx(0.22));
  CHECK(b.execute("T-", SimTime{}) == B12Base::Result::ok);
  CHECK(b.translation_velocity() == Approx(-0.22));
  CHECK(b.execute("R+", SimTime{}) == B12Base::Result::ok);
  CHECK(b.execute("RV 0384", SimTime{}) == B12Base::Result::ok);
  CHECK(b.rotation_velocity() == Approx(-deg(90))); // R+ is clockwise
  CHECK(b.execute("R-", SimTime{}) == B12Base::Result::ok);
  CHECK(b.rotation_velocity() == Approx(deg(90)));
  CHECK(b.execute("KI", SimTime{}) == B12Base::Result::ok);
  CHECK_FALSE(b.moving());
  CHECK(b.execute("TV 12", SimTime{}) == B12Base::Result::bad_argument);
  CHECK(b.execute("RV 00G0", SimTime{}) == B12Base::Result::bad_argument);
  CHECK(b.execute("XX", SimTime{}) == B12Base::Result::unknown_command);
}

TEST_CASE("B12: velocities persist until changed - translation moves along the heading", "[devices]") {
  B12Base b(B12Def{}, Pose{Vec2(1, 2), deg(90)}, SimTime{});
  b.execute("T+", SimTime{});
  b.execute("TV 0064", SimTime::from_ms(500)); // 0.1 m/s from t = 0.5 s
  b.advance_to(SimTime::from_ms(2500));
  CHECK(b.pose().position.x() == Approx(1.0).margin(1e-12));
  CHECK(b.pose().position.y() == Approx(2.2));
}

TEST_CASE("B12: rotation in place turns without moving", "[devices]") {
  B12Base b(B12Def{}, Pose{}, SimTime{});
  b.execute("R+", SimTime{});
  b.execute("RV 0384", SimTime{});
  b.advance_to(SimTime::from_s(1));
  CHECK(b.pose().heading_rad == Approx(-deg(90)));
  CHECK(b.pose().position.norm() == 0.0);
}

TEST_CASE("B12: translation and rotation together trace an exact arc", "[devices]") {
  B12Def def;
  def.rotation_radps_per_count = 0.001; // rad/s per count
  B12Base b(def, Pose{}, SimTime{});
  b.execute("TV 0064", SimTime{}); // 0.1 m/s
  b.execute("R-", SimTime{});
  b.execute("RV 0064", SimTime{}); // 0.1 rad/s CCW: radius 1 m
  // Half a circle, in many small steps or one: the same end point, (0, 2) heading π.
  B12Base stepwise = b;
  const auto half = SimTime::from_seconds(std::numbers::pi / 0.1);
  b.advance_to(half);
  for (int i = 1; i <= 1000; ++i) stepwise.advance_to(half.scaled(i / 1000.0));
  for (const B12Base* x : {&b, &stepwise}) {
    CHECK(x->pose().position.x() == Approx(0.0).margin(1e-6));
    CHECK(x->pose().position.y() == Approx(2.0).margin(1e-6));
    CHECK(std::abs(x->pose().heading_rad) == Approx(std::numbers::pi).margin(1e-6));
  }
}

TEST_CASE("B12: motor commands render as Table 5.1 text", "[devices]") {
  CHECK(direction_command({Axis::translation, true, 0}) == "T+");
  CHECK(direction_command({Axis::rotation, false, 0}) == "R-");
  CHECK(velocity_command({Axis::translation, true, 0xDC}) == "TV 00DC");
  CHECK(velocity_command({Axis::rotation, true, 0x28}) == "RV 0028");
  // Every count: four upper-case hex digits after the axis, as hex4 writes them.
  for (std::uint32_t v = 0; v <= 0xFFFF; ++v) {
    const auto count = static_cast<std::uint16_t>(v);
    REQUIRE(velocity_command({Axis::translation, false, count}) == "TV " + dqlcs::hex4(count));
    REQUIRE(velocity_command({Axis::rotation, true, count}) == "RV " + dqlcs::hex4(count));
  }
}

TEST_CASE("B12: a stretch begins when the velocities change, not when the base is advanced or told the same",
          "[devices]") {
  B12Base b(B12Def{}, Pose{Vec2(1, 2), 0.0}, SimTime{});
  b.execute("TV 00DC", SimTime::from_ms(100)); // 0.22 m/s from 0.1 s
  for (int k = 2; k <= 9; ++k) b.advance_to(SimTime::from_ms(100 * k));
  b.execute("T+", SimTime::from_ms(950)); // already forward: the same stretch
  CHECK(b.stretch_start() == SimTime::from_ms(100));
  const Motion m = b.stretch_at(SimTime::from_ms(1100));
  CHECK(m.start.position.x() == Approx(1.22));
  CHECK(m.v_mps == Approx(0.22));
  // Reckoned from where the stretch began, bit for bit, however often the base was advanced.
  CHECK(m.start.position == Motion{Pose{Vec2(1, 2), 0.0}, 0.22, 0.0}.at(1.0).position);
  b.execute("T-", SimTime::from_ms(1200));
  CHECK(b.stretch_start() == SimTime::from_ms(1200));
  CHECK(b.stretch_at(SimTime::from_ms(1200)).start.position == b.pose().position);
}

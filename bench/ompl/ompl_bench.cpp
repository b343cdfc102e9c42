// OMPL side of the side-by-side benchmark: reads a silrrt scene file (any of
// the four robots; box, ball and convex polygon obstacles), plans with one
// OMPL planner until its first solution, and prints one CSV line per seed:
//   scene,planner,seed,solved,time_ms,cost,checks
// (checks: configurations tested, all links of a snake counting as one, plus
// exact segment tests for the point robots: silrrt's collision_checks.)
// Validity is the same as silrrt's (docs/protocol.md section 1):
// - point robots: a configuration is invalid inside (or touching) an
//   obstacle, and a motion is checked with an exact segment test against
//   every obstacle;
// - rigid2d and snake2d: a configuration is valid when every body corner is
//   inside the bounds, no link touches an obstacle (separating-axis tests for
//   rectangles and polygons, clamped distance for balls), the joints are within their
//   limits and snake links 1 and 3 do not overlap; a motion is valid when
//   every pose interpolated at steps of at most collision_resolution / 2
//   (silrrt's MOTION_SUBDIVISION) is valid, the end pose included.
// The state space uses silrrt's metric: sqrt(|dxy|^2 + sum (w * dangle)^2),
// the heading along the shorter arc, joints as plain differences.
//
// Build: g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3
//        ompl_bench.cpp -lompl -o ompl_bench
// Usage: ompl_bench SCENE.json PLANNER SEEDS   (PLANNER: RRTstar, RRTConnect,
//        InformedRRTstar, BITstar)

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Vec = std::array<double, 3>;

// Whether the projections [amin, amax] and [bmin, bmax] are apart on the axis
// (ax, ay), for the corners of two convex outlines; touching is not apart.
static bool apart_on(double ax, double ay, const std::vector<std::array<double, 2>> &a,
                     const std::vector<std::array<double, 2>> &b) {
    double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
    for (const auto &p : a) {
        double d = p[0] * ax + p[1] * ay;
        amin = std::min(amin, d), amax = std::max(amax, d);
    }
    for (const auto &p : b) {
        double d = p[0] * ax + p[1] * ay;
        bmin = std::min(bmin, d), bmax = std::max(bmax, d);
    }
    return amax < bmin || bmax < amin;
}

// Separating-axis test of two convex outlines (a segment is an outline of
// two points): the edge normals of both; touching counts as overlap.
static bool convex_overlap(const std::vector<std::array<double, 2>> &a,
                           const std::vector<std::array<double, 2>> &b) {
    for (const auto *poly : {&a, &b}) {
        size_t n = poly->size();
        for (size_t i = 0; i < n; ++i) {
            const auto &p = (*poly)[i], &q = (*poly)[(i + 1) % n];
            double ax = q[1] - p[1], ay = p[0] - q[0];
            if (ax == 0 && ay == 0) continue;
            if (apart_on(ax, ay, a, b)) return false;
        }
    }
    return true;
}

// One obstacle in its own frame: a box (half extents, rotation R so that
// world = c + R * local), a ball, or (2D) a convex polygon in world
// coordinates.
struct Obstacle {
    bool ball = false;
    std::vector<std::array<double, 2>> polygon;
    Vec c{0, 0, 0};
    Vec h{0, 0, 0};
    double r = 0;
    double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    Vec to_local(const Vec &p) const {
        Vec d{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        Vec l{0, 0, 0};
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) l[i] += R[j][i] * d[j];  // R^T d
        return l;
    }

    // Whether the segment a-b touches the obstacle (touching counts).
    bool hits_segment(const Vec &a, const Vec &b, int dims) const {
        if (!polygon.empty()) return convex_overlap(polygon, {{a[0], a[1]}, {b[0], b[1]}});
        if (ball) {
            Vec d{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
            Vec m{a[0] - c[0], a[1] - c[1], a[2] - c[2]};
            double dd = 0, md = 0;
            for (int i = 0; i < dims; ++i) {
                dd += d[i] * d[i];
                md += m[i] * d[i];
            }
            double t = dd > 0 ? std::max(0.0, std::min(1.0, -md / dd)) : 0.0;
            double dist2 = 0;
            for (int i = 0; i < dims; ++i) {
                double v = m[i] + t * d[i];
                dist2 += v * v;
            }
            return dist2 <= r * r;
        }
        // Slab test in the box frame.
        Vec la = to_local(a), lb = to_local(b);
        double t0 = 0, t1 = 1;
        for (int i = 0; i < dims; ++i) {
            double d = lb[i] - la[i];
            if (std::fabs(d) < 1e-15) {
                if (la[i] < -h[i] || la[i] > h[i]) return false;
                continue;
            }
            double u = (-h[i] - la[i]) / d, v = (h[i] - la[i]) / d;
            if (u > v) std::swap(u, v);
            t0 = std::max(t0, u);
            t1 = std::min(t1, v);
            if (t0 > t1) return false;
        }
        return true;
    }
};

static std::vector<Obstacle> obstacles;
static long checks = 0;  // collision checks of the current plan
static int dims = 2;  // configuration dimensions
static int work_dims = 2;  // workspace dimensions

// The planar robots' parameters (docs/protocol.md section 1 defaults).
enum class Kind { Point2d, Point3d, Rigid2d, Snake2d };
static Kind kind = Kind::Point2d;
static double half_x = 1.5, half_y = 0.5;  // rigid2d
static double offset_x = 0, offset_y = 0;  // rigid2d: the rectangle's centre in the robot frame
static double link_length = 2.0, link_width = 0.4, joint_limit = M_PI / 4;  // snake2d
static double angle_weight = 1.0;
static double resolution = 0.1;
static double bounds_lo[3], bounds_hi[3];

static double wrap_angle(double a) {
    double w = std::fmod(a + M_PI, 2 * M_PI);
    if (w < 0) w += 2 * M_PI;
    return w - M_PI;
}

static double shortest_diff(double a, double b) { return wrap_angle(b - a); }

// A rectangle in the plane: centre, heading and half extents.
struct Rect {
    double cx, cy, angle, hx, hy;
    void corners(double out[4][2]) const {
        double c = cos(angle), s = sin(angle);
        const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
        for (int i = 0; i < 4; ++i) {
            double lx = sx[i] * hx, ly = sy[i] * hy;
            out[i][0] = cx + c * lx - s * ly;
            out[i][1] = cy + s * lx + c * ly;
        }
    }
};

// Separating-axis test of two rectangles; touching counts as overlap.
static bool rects_overlap(const Rect &a, const Rect &b) {
    const Rect *rs[2] = {&a, &b};
    double ca[4][2], cb[4][2];
    a.corners(ca);
    b.corners(cb);
    for (const Rect *r : rs) {
        for (int k = 0; k < 2; ++k) {
            double ax = k == 0 ? cos(r->angle) : -sin(r->angle);
            double ay = k == 0 ? sin(r->angle) : cos(r->angle);
            double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
            for (int i = 0; i < 4; ++i) {
                double pa = ca[i][0] * ax + ca[i][1] * ay, pb = cb[i][0] * ax + cb[i][1] * ay;
                amin = std::min(amin, pa), amax = std::max(amax, pa);
                bmin = std::min(bmin, pb), bmax = std::max(bmax, pb);
            }
            if (amax < bmin || bmax < amin) return false;
        }
    }
    return true;
}

// Whether a rectangle touches one 2D obstacle.
static bool rect_hits(const Rect &r, const Obstacle &o) {
    if (!o.polygon.empty()) {
        double cs[4][2];
        r.corners(cs);
        return convex_overlap(o.polygon, {{cs[0][0], cs[0][1]}, {cs[1][0], cs[1][1]},
                                          {cs[2][0], cs[2][1]}, {cs[3][0], cs[3][1]}});
    }
    if (o.ball) {
        double dx = o.c[0] - r.cx, dy = o.c[1] - r.cy;
        double c = cos(r.angle), s = sin(r.angle);
        double lx = c * dx + s * dy, ly = -s * dx + c * dy;
        double qx = std::max(-r.hx, std::min(r.hx, lx)), qy = std::max(-r.hy, std::min(r.hy, ly));
        return (lx - qx) * (lx - qx) + (ly - qy) * (ly - qy) <= o.r * o.r;
    }
    // The obstacle's heading: R = Rz(angle), so R[1][0] = sin, R[0][0] = cos.
    Rect b{o.c[0], o.c[1], atan2(o.R[1][0], o.R[0][0]), o.h[0], o.h[1]};
    return rects_overlap(r, b);
}

// The body of the rigid rectangle or the snake at configuration q.
static int body(const double *q, Rect out[3]) {
    if (kind == Kind::Rigid2d) {
        double c = cos(q[2]), s = sin(q[2]);
        out[0] = Rect{q[0] + c * offset_x - s * offset_y, q[1] + s * offset_x + c * offset_y, q[2],
                      half_x, half_y};
        return 1;
    }
    double x = q[0], y = q[1], phi = q[2], h = link_length * 0.5;
    for (int i = 0; i < 3; ++i) {
        if (i > 0) phi += q[2 + i];
        double c = cos(phi), s = sin(phi);
        out[i] = Rect{x + h * c, y + h * s, phi, h, link_width * 0.5};
        x += link_length * c;
        y += link_length * s;
    }
    return 3;
}

static bool body_valid(const double *q) {
    ++checks;
    for (int i = 0; i < dims; ++i)
        if (!std::isfinite(q[i])) return false;
    if (kind == Kind::Snake2d && (std::fabs(q[3]) > joint_limit || std::fabs(q[4]) > joint_limit))
        return false;
    Rect rs[3];
    int n = body(q, rs);
    for (int i = 0; i < n; ++i) {
        double cs[4][2];
        rs[i].corners(cs);
        for (auto &c : cs)
            for (int k = 0; k < 2; ++k)
                if (c[k] < bounds_lo[k] || c[k] > bounds_hi[k]) return false;
    }
    for (int i = 0; i < n; ++i)
        for (const auto &o : obstacles)
            if (rect_hits(rs[i], o)) return false;
    return !(n == 3 && rects_overlap(rs[0], rs[2]));
}

// Coordinates 0 and 1 are positions, 2 the heading (circular), 3.. joints.
static double coord_delta(int i, double a, double b) {
    if (i < 2) return b - a;
    return angle_weight * (i == 2 ? shortest_diff(a, b) : b - a);
}

// R^n with silrrt's weighted, wrapping metric for the planar bodies.
class BodySpace : public ob::RealVectorStateSpace {
  public:
    explicit BodySpace(unsigned int n) : ob::RealVectorStateSpace(n) {}
    double distance(const ob::State *a, const ob::State *b) const override {
        const double *x = a->as<StateType>()->values, *y = b->as<StateType>()->values;
        double s = 0;
        for (int i = 0; i < dims; ++i) {
            double d = coord_delta(i, x[i], y[i]);
            s += d * d;
        }
        return std::sqrt(s);
    }
    void interpolate(const ob::State *from, const ob::State *to, double t,
                     ob::State *state) const override {
        const double *x = from->as<StateType>()->values, *y = to->as<StateType>()->values;
        double *z = state->as<StateType>()->values;
        for (int i = 0; i < dims; ++i)
            z[i] = i == 2 ? wrap_angle(x[i] + t * shortest_diff(x[i], y[i])) : x[i] + t * (y[i] - x[i]);
    }
    void enforceBounds(ob::State *state) const override {
        double *z = state->as<StateType>()->values;
        z[2] = wrap_angle(z[2]);
        ob::RealVectorStateSpace::enforceBounds(state);
    }
    bool satisfiesBounds(const ob::State *state) const override {
        ob::State *copy = allocState();
        copyState(copy, state);
        copy->as<StateType>()->values[2] = wrap_angle(copy->as<StateType>()->values[2]);
        bool ok = ob::RealVectorStateSpace::satisfiesBounds(copy);
        freeState(copy);
        return ok;
    }
};

static Vec state_vec(const ob::State *s) {
    const auto *v = s->as<ob::RealVectorStateSpace::StateType>();
    Vec p{0, 0, 0};
    for (int i = 0; i < dims; ++i) p[i] = v->values[i];
    return p;
}

static bool free_segment(const Vec &a, const Vec &b) {
    ++checks;
    for (const auto &o : obstacles)
        if (o.hits_segment(a, b, dims)) return false;
    return true;
}

// A motion validator whose "last valid state" report is the motion's start
// (the planners here only need the yes/no answer).
class WholeMotionValidator : public ob::MotionValidator {
  public:
    using ob::MotionValidator::MotionValidator;
    using ob::MotionValidator::checkMotion;
    bool checkMotion(const ob::State *s1, const ob::State *s2,
                     std::pair<ob::State *, double> &last) const override {
        bool ok = checkMotion(s1, s2);
        if (!ok) {
            si_->copyState(last.first, s1);
            last.second = 0.0;
        }
        return ok;
    }
};

class ExactMotionValidator : public WholeMotionValidator {
  public:
    using WholeMotionValidator::WholeMotionValidator;
    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        bool ok = free_segment(state_vec(s1), state_vec(s2));
        ok ? ++valid_ : ++invalid_;
        return ok;
    }
};

// Poses at steps of at most resolution / 2 along the motion, the end pose
// included (the start pose is a tree node, valid already).
class SampledMotionValidator : public WholeMotionValidator {
  public:
    using WholeMotionValidator::WholeMotionValidator;
    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        double d = si_->distance(s1, s2);
        int steps = std::max(1, (int)std::ceil(d / (resolution / 2.0)));
        ob::State *q = si_->allocState();
        bool ok = true;
        for (int i = 1; i <= steps && ok; ++i) {
            si_->getStateSpace()->interpolate(s1, s2, (double)i / steps, q);
            ok = body_valid(q->as<ob::RealVectorStateSpace::StateType>()->values);
        }
        si_->freeState(q);
        ok ? ++valid_ : ++invalid_;
        return ok;
    }
};

// Rotation matrix R = Rx(a) * Ry(b) * Rz(c), as glam's EulerRot::XYZ.
static void euler_xyz(double a, double b, double c, double R[3][3]) {
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double X[3][3] = {{1, 0, 0}, {0, ca, -sa}, {0, sa, ca}};
    double Y[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
    double Z[3][3] = {{cc, -sc, 0}, {sc, cc, 0}, {0, 0, 1}};
    double XY[3][3] = {};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) XY[i][j] += X[i][k] * Y[k][j];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            R[i][j] = 0;
            for (int k = 0; k < 3; ++k) R[i][j] += XY[i][k] * Z[k][j];
        }
}

int main(int argc, char **argv) {
    if (argc != 4) {
        std::cerr << "usage: ompl_bench SCENE.json PLANNER SEEDS\n";
        return 2;
    }
    std::ifstream in(argv[1]);
    if (!in) {
        std::cerr << argv[1] << ": cannot open\n";
        return 2;
    }
    nlohmann::json scene = nlohmann::json::parse(in);
    const auto &robot = scene["robot"];
    std::string kind_name = robot["kind"];
    if (kind_name == "point2d") {
        kind = Kind::Point2d, dims = 2, work_dims = 2;
    } else if (kind_name == "point3d") {
        kind = Kind::Point3d, dims = 3, work_dims = 3;
    } else if (kind_name == "rigid2d") {
        kind = Kind::Rigid2d, dims = 3, work_dims = 2;
        if (robot.contains("half_extents")) {
            half_x = robot["half_extents"][0];
            half_y = robot["half_extents"][1];
        }
        if (robot.contains("offset")) {
            offset_x = robot["offset"][0];
            offset_y = robot["offset"][1];
        }
    } else if (kind_name == "snake2d") {
        kind = Kind::Snake2d, dims = 5, work_dims = 2;
        link_length = robot.value("link_length", link_length);
        link_width = robot.value("link_width", link_width);
        joint_limit = robot.value("joint_limit", joint_limit);
    } else {
        std::cerr << argv[1] << ": robot.kind: unknown robot " << kind_name << "\n";
        return 3;
    }
    angle_weight = robot.value("angle_weight", angle_weight);
    const bool planar_body = kind == Kind::Rigid2d || kind == Kind::Snake2d;
    for (int i = 0; i < work_dims; ++i) {
        bounds_lo[i] = scene["bounds"]["min"][i];
        bounds_hi[i] = scene["bounds"]["max"][i];
    }
    // silrrt's defaults follow the scene's size: k = its largest side / 32
    // (docs/protocol.md section 1, "Any scale").
    double k = 0;
    for (int i = 0; i < work_dims; ++i) k = std::max(k, (bounds_hi[i] - bounds_lo[i]) / 32.0);
    resolution = scene.value("collision_resolution", 0.1 * k);
    const double step = scene.value("step_size", 2.0 * k);
    for (const auto &o : scene["obstacles"]) {
        Obstacle ob_;
        if (o.contains("polygon")) {
            for (const auto &v : o["polygon"]["vertices"]) ob_.polygon.push_back({v[0], v[1]});
        } else if (o.contains("ball")) {
            ob_.ball = true;
            for (int i = 0; i < work_dims; ++i) ob_.c[i] = o["ball"]["center"][i];
            ob_.r = o["ball"]["radius"];
        } else {
            const auto &b = o["box"];
            for (int i = 0; i < work_dims; ++i) {
                ob_.c[i] = b["center"][i];
                ob_.h[i] = b["half_extents"][i];
            }
            if (work_dims == 2 && b.contains("angle")) {
                double a = b["angle"];
                euler_xyz(0, 0, a, ob_.R);
            } else if (work_dims == 3 && b.contains("rotation")) {
                euler_xyz(b["rotation"][0], b["rotation"][1], b["rotation"][2], ob_.R);
            }
        }
        obstacles.push_back(ob_);
    }
    double goal_radius = scene.value("goal_radius", 1.0 * k);
    std::string planner_name = argv[2];
    int seeds = std::stoi(argv[3]);
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    std::unique_ptr<std::ofstream> paths_out;
    if (const char *f = std::getenv("OMPL_PATHS")) paths_out = std::make_unique<std::ofstream>(f, std::ios::app);

    for (int seed = 0; seed < seeds; ++seed) {
        ompl::RNG::setSeed(seed + 1);
        std::shared_ptr<ob::RealVectorStateSpace> space =
            planar_body ? std::make_shared<BodySpace>(dims)
                        : std::make_shared<ob::RealVectorStateSpace>(dims);
        ob::RealVectorBounds bounds(dims);
        for (int i = 0; i < work_dims; ++i) {
            bounds.setLow(i, bounds_lo[i]);
            bounds.setHigh(i, bounds_hi[i]);
        }
        if (planar_body) {
            bounds.setLow(2, -M_PI);
            bounds.setHigh(2, M_PI);
            for (int i = 3; i < dims; ++i) {
                bounds.setLow(i, -joint_limit);
                bounds.setHigh(i, joint_limit);
            }
        }
        space->setBounds(bounds);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        if (planar_body) {
            si->setStateValidityChecker([](const ob::State *s) {
                return body_valid(s->as<ob::RealVectorStateSpace::StateType>()->values);
            });
            si->setMotionValidator(std::make_shared<SampledMotionValidator>(si));
        } else {
            si->setStateValidityChecker([](const ob::State *s) {
                Vec p = state_vec(s);
                return free_segment(p, p);
            });
            si->setMotionValidator(std::make_shared<ExactMotionValidator>(si));
        }
        si->setup();
        ob::ScopedState<> start(space), goal(space);
        for (int i = 0; i < dims; ++i) {
            start[i] = scene["start"][i];
            goal[i] = scene["goal"][i];
        }
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        pdef->setStartAndGoalStates(start, goal, goal_radius);
        // Any solution satisfies the objective: the optimising planners stop
        // at their first one, like silrrt's first-solution mode.
        auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
        objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
        pdef->setOptimizationObjective(objective);
        ob::PlannerPtr planner;
        if (planner_name == "RRTstar") {
            auto p = std::make_shared<og::RRTstar>(si);
            p->setRange(step);
            p->setGoalBias(0.05);
            planner = p;
        } else if (planner_name == "RRTConnect") {
            auto p = std::make_shared<og::RRTConnect>(si);
            p->setRange(step);
            planner = p;
        } else if (planner_name == "InformedRRTstar") {
            auto p = std::make_shared<og::InformedRRTstar>(si);
            p->setRange(step);
            planner = p;
        } else if (planner_name == "BITstar") {
            planner = std::make_shared<og::BITstar>(si);
        } else {
            std::cerr << "unknown planner " << planner_name << "\n";
            return 2;
        }
        planner->setProblemDefinition(pdef);
        checks = 0;
        auto t0 = std::chrono::steady_clock::now();
        planner->setup();
        auto ptc = ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(2.0),
                                                     ob::exactSolnPlannerTerminationCondition(pdef));
        ob::PlannerStatus status = planner->solve(ptc);
        auto t1 = std::chrono::steady_clock::now();
        bool solved = status == ob::PlannerStatus::EXACT_SOLUTION;
        double cost = solved ? pdef->getSolutionPath()->as<og::PathGeometric>()->length() : NAN;
        // With OMPL_PATHS=FILE each solution path is appended to FILE as one
        // JSON line, for `silrrt check SCENE --paths FILE` to audit.
        if (solved && paths_out) {
            nlohmann::json waypoints = nlohmann::json::array();
            for (const ob::State *st : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates()) {
                const double *v = st->as<ob::RealVectorStateSpace::StateType>()->values;
                waypoints.push_back(std::vector<double>(v, v + dims));
            }
            *paths_out << waypoints.dump() << "\n";
        }
        double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        std::cout << argv[1] << "," << planner_name << "," << seed << "," << solved << "," << ms
                  << "," << cost << "," << checks << "\n";
    }
    return 0;
}

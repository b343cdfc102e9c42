// OMPL side of the side-by-side benchmark: reads a silrrt scene file
// (point2d or point3d robots, box and ball obstacles), plans with one OMPL
// planner until its first solution, and prints one CSV line per seed:
//   scene,planner,seed,solved,time_ms,cost
// Validity is the same as silrrt's for point robots: a configuration is
// invalid inside (or touching) an obstacle, and a motion is checked with an
// exact segment test against every obstacle.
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

// One obstacle in its own frame: a box (half extents, rotation R so that
// world = c + R * local) or a ball.
struct Obstacle {
    bool ball = false;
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
static int dims = 2;

static Vec state_vec(const ob::State *s) {
    const auto *v = s->as<ob::RealVectorStateSpace::StateType>();
    Vec p{0, 0, 0};
    for (int i = 0; i < dims; ++i) p[i] = v->values[i];
    return p;
}

static bool free_segment(const Vec &a, const Vec &b) {
    for (const auto &o : obstacles)
        if (o.hits_segment(a, b, dims)) return false;
    return true;
}

class ExactMotionValidator : public ob::MotionValidator {
  public:
    using ob::MotionValidator::MotionValidator;
    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        bool ok = free_segment(state_vec(s1), state_vec(s2));
        ok ? ++valid_ : ++invalid_;
        return ok;
    }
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
    std::string kind = scene["robot"]["kind"];
    if (kind != "point2d" && kind != "point3d") {
        std::cerr << argv[1] << ": robot " << kind << " is not supported here (point robots only)\n";
        return 3;
    }
    dims = kind == "point2d" ? 2 : 3;
    for (const auto &o : scene["obstacles"]) {
        Obstacle ob_;
        if (o.contains("ball")) {
            ob_.ball = true;
            for (int i = 0; i < dims; ++i) ob_.c[i] = o["ball"]["center"][i];
            ob_.r = o["ball"]["radius"];
        } else {
            const auto &b = o["box"];
            for (int i = 0; i < dims; ++i) {
                ob_.c[i] = b["center"][i];
                ob_.h[i] = b["half_extents"][i];
            }
            if (dims == 2 && b.contains("angle")) {
                double a = b["angle"];
                euler_xyz(0, 0, a, ob_.R);
            } else if (dims == 3 && b.contains("rotation")) {
                euler_xyz(b["rotation"][0], b["rotation"][1], b["rotation"][2], ob_.R);
            }
        }
        obstacles.push_back(ob_);
    }
    double goal_radius = scene.value("goal_radius", 1.0);
    std::string planner_name = argv[2];
    int seeds = std::stoi(argv[3]);
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);

    for (int seed = 0; seed < seeds; ++seed) {
        ompl::RNG::setSeed(seed + 1);
        auto space = std::make_shared<ob::RealVectorStateSpace>(dims);
        ob::RealVectorBounds bounds(dims);
        for (int i = 0; i < dims; ++i) {
            bounds.setLow(i, scene["bounds"]["min"][i]);
            bounds.setHigh(i, scene["bounds"]["max"][i]);
        }
        space->setBounds(bounds);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker([](const ob::State *s) {
            Vec p = state_vec(s);
            return free_segment(p, p);
        });
        si->setMotionValidator(std::make_shared<ExactMotionValidator>(si));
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
            p->setRange(2.0);
            p->setGoalBias(0.05);
            planner = p;
        } else if (planner_name == "RRTConnect") {
            auto p = std::make_shared<og::RRTConnect>(si);
            p->setRange(2.0);
            planner = p;
        } else if (planner_name == "InformedRRTstar") {
            auto p = std::make_shared<og::InformedRRTstar>(si);
            p->setRange(2.0);
            planner = p;
        } else if (planner_name == "BITstar") {
            planner = std::make_shared<og::BITstar>(si);
        } else {
            std::cerr << "unknown planner " << planner_name << "\n";
            return 2;
        }
        planner->setProblemDefinition(pdef);
        auto t0 = std::chrono::steady_clock::now();
        planner->setup();
        auto ptc = ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(2.0),
                                                     ob::exactSolnPlannerTerminationCondition(pdef));
        ob::PlannerStatus status = planner->solve(ptc);
        auto t1 = std::chrono::steady_clock::now();
        bool solved = status == ob::PlannerStatus::EXACT_SOLUTION;
        double cost = solved ? pdef->getSolutionPath()->as<og::PathGeometric>()->length() : NAN;
        double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        std::cout << argv[1] << "," << planner_name << "," << seed << "," << solved << "," << ms
                  << "," << cost << "\n";
    }
    return 0;
}

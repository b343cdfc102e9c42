//! Planning-core micro-benchmarks: collision checks per robot (and in 2D
//! with the boxes as polygons), point-robot
//! motion checks, nearest
//! neighbour query + insert, RRT*'s k-nearest query, and time to first solution of RRT-Connect and
//! RRT* on a 2D and a 3D shipped scene, and of RRT-Connect and BiRRT* on a
//! rigid-body and a snake scene. Run with `cargo bench --bench core`.

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use silrrt::generate::{Env, SetKind, generate_workspace};
use silrrt::planner::nn::KdTree;
use silrrt::planner::{PlanSettings, bidir, plan_uniform, single};
use silrrt::{Config, Scene};
use std::hint::black_box;

fn scene(name: &str) -> Scene {
    Scene::load(format!("{}/scenes/{name}", env!("CARGO_MANIFEST_DIR"))).expect("shipped scene")
}

fn collision_checks(c: &mut Criterion) {
    let mut g = c.benchmark_group("collision_check");
    const N: usize = 1000;
    g.throughput(Throughput::Elements(N as u64));
    for env in Env::ALL {
        let ws =
            generate_workspace(env, SetKind::Test, &SetKind::Test.spec(), 0).expect("workspace");
        let scene = &ws.scenes[0];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let configs: Vec<_> = (0..N)
            .map(|_| scene.robot.sample_uniform(&scene.bounds, &mut rng))
            .collect();
        let check_all = |scene: &Scene| {
            let mut checker = scene.checker();
            let mut free = 0;
            for q in &configs {
                free += checker.config_valid(black_box(q)) as usize;
            }
            free
        };
        g.bench_function(env.name(), |b| b.iter(|| check_all(scene)));
        // The same geometry with every box as the polygon of its corners:
        // what a polygon costs against the box lanes.
        if scene.bounds.dims == 2 {
            let as_polygons = boxes_as_polygons(scene);
            assert_eq!(check_all(&as_polygons), check_all(scene), "{}", env.name());
            g.bench_function(format!("{}/boxes-as-polygons", env.name()), |b| {
                b.iter(|| check_all(&as_polygons))
            });
        }
    }
    g.finish();
}

/// `scene` with each 2D box replaced by the convex polygon of its corners.
fn boxes_as_polygons(scene: &Scene) -> Scene {
    use silrrt::geometry::Obstacle;
    use silrrt::geometry::obstacle::rect_corners;
    let mut parts = scene.parts();
    for o in &mut parts.obstacles {
        if let Obstacle::Box2d {
            center,
            half_extents,
            angle,
        } = *o
        {
            let vertices = rect_corners(center, half_extents, angle).to_vec();
            *o = Obstacle::Polygon2d { vertices };
        }
    }
    Scene::draft(parts).expect("the same geometry")
}

/// Motion checks of the point robots: segments of at most one step (2.0)
/// from random points, the planners' commonest query.
fn motion_checks(c: &mut Criterion) {
    let mut g = c.benchmark_group("motion_check");
    const N: usize = 1000;
    g.throughput(Throughput::Elements(N as u64));
    for env in [Env::TwoD, Env::ThreeD] {
        for set in [SetKind::Test, SetKind::TestHard] {
            let ws = generate_workspace(env, set, &set.spec(), 0).expect("workspace");
            let scene = &ws.scenes[0];
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
            let motions: Vec<_> = (0..N)
                .map(|_| {
                    let a = scene.robot.sample_uniform(&scene.bounds, &mut rng);
                    let b = scene.robot.sample_uniform(&scene.bounds, &mut rng);
                    let t = (2.0 / scene.robot.distance(&a, &b)).min(1.0);
                    (a, scene.robot.interpolate(&a, &b, t))
                })
                .collect();
            g.bench_function(format!("{}/{}", env.name(), set.name()), |b| {
                b.iter(|| {
                    let mut checker = scene.checker();
                    let mut free = 0;
                    for (a, z) in &motions {
                        free += checker.motion_valid(black_box(a), black_box(z)) as usize;
                    }
                    free
                })
            });
        }
    }
    g.finish();
}

/// `size` uniform configurations of `env`'s robot to insert, then `BATCH`
/// to query, from one seeded stream.
fn uniform_configs(env: Env, size: usize, seed: u64) -> (Vec<Config>, Vec<Config>) {
    let robot = env.robot();
    let bounds = silrrt::generate::workspace_bounds(robot.workspace_dims());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut draw = |n| -> Vec<Config> {
        (0..n)
            .map(|_| robot.sample_uniform(&bounds, &mut rng))
            .collect()
    };
    let points = draw(size);
    (points, draw(BATCH))
}

/// A tree of `points` grown by inserts, as a planner grows one (a clone
/// would hold no room to grow, and its first insert would pay for copying
/// it), with room for `BATCH` more.
fn grown_tree(env: Env, points: &[Config]) -> KdTree {
    let robot = env.robot();
    let mut tree = KdTree::new(robot.coord_kinds(), robot.dims(), points.len() + BATCH);
    for p in points {
        tree.insert(*p);
    }
    tree
}

/// Queries per nearest-neighbour benchmark iteration.
const BATCH: usize = 100;

fn nearest_neighbour(c: &mut Criterion) {
    let mut g = c.benchmark_group("nearest_plus_insert");
    g.throughput(Throughput::Elements(BATCH as u64));
    for (env, size) in [
        (Env::ThreeD, 30),
        (Env::ThreeD, 300),
        (Env::TwoD, 1000),
        (Env::TwoD, 10_000),
        (Env::Rigid, 3000),
        (Env::Snake, 1000),
        (Env::Snake, 10_000),
    ] {
        let (points, queries) = uniform_configs(env, size, 2);
        g.bench_function(format!("{}/{size}", env.name()), |b| {
            b.iter_batched(
                || grown_tree(env, &points),
                |mut t| {
                    for q in &queries {
                        black_box(t.nearest(q));
                        t.insert(*q);
                    }
                    t
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

/// RRT*'s neighbour query: the `rewire_k` nearest of a tree of uniform
/// samples, per robot (the rigid body's and the snake's headings wrap).
fn k_nearest_neighbours(c: &mut Criterion) {
    let mut g = c.benchmark_group("k_nearest");
    g.throughput(Throughput::Elements(BATCH as u64));
    for env in [Env::TwoD, Env::Rigid, Env::ThreeD, Env::Snake] {
        let size = 3000;
        let (points, queries) = uniform_configs(env, size, 3);
        let mut tree = grown_tree(env, &points);
        let k = silrrt::planner::rewire_k(size, env.robot().dims());
        let mut out = Vec::with_capacity(k);
        g.bench_function(format!("{}/{size}", env.name()), |b| {
            b.iter(|| {
                for q in &queries {
                    tree.k_nearest(q, k, &mut out);
                    black_box(&out);
                }
            })
        });
    }
    g.finish();
}

fn first_solution(c: &mut Criterion) {
    let mut g = c.benchmark_group("first_solution");
    // RRT* for the point robots; BiRRT* for the rectangles, whose RRT* plans
    // on these scenes vary from milliseconds to a third of a second.
    let point: [&dyn silrrt::planner::Planner; 2] = [&bidir::RrtConnect, &single::RrtStar];
    let body: [&dyn silrrt::planner::Planner; 2] = [&bidir::RrtConnect, &bidir::BiRrtStar];
    for (file, planners) in [
        ("2d-forest.json", point),
        ("3d-clutter.json", point),
        ("rigid-warehouse.json", body),
        ("snake-garden.json", body),
    ] {
        let scene = scene(file);
        for planner in planners {
            let mut seed = 0;
            g.bench_function(
                format!("{}/{}", planner.name(), file.trim_end_matches(".json")),
                |b| {
                    b.iter(|| {
                        seed += 1;
                        let settings = PlanSettings {
                            max_samples: 100_000,
                            seed,
                            ..PlanSettings::default()
                        };
                        let out = plan_uniform(&scene, planner, &settings);
                        assert!(out.solved);
                        out
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    collision_checks,
    motion_checks,
    nearest_neighbour,
    k_nearest_neighbours,
    first_solution
);
criterion_main!(benches);

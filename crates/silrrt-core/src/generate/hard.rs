//! Hard layouts for the `*-hard` sets (`docs/protocol.md` §2): walls with
//! narrow gaps, bug traps, mazes with doors, and pockets, sized to the robot,
//! with a few random obstacles as clutter. Each layout also says where its
//! scenarios go (two regions, start in one and goal in the other), so that a
//! scenario has to pass the hard part instead of avoiding it.

use crate::geometry::Obstacle;
use crate::robot::Robot;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::WORKSPACE_SIZE;

/// Thickness of walls, world units.
pub const WALL: f64 = 1.0;

/// The four families; workspace `i` of a hard set is family `i % 4`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// A wall across the workspace with 1–3 gaps (3D: windows).
    Wall,
    /// A U (3D: an open box) around one end, open away from the other end.
    BugTrap,
    /// A grid of cells whose walls have one door each on a spanning tree
    /// (3D: two walls with windows out of line).
    Maze,
    /// Three U-shaped pockets; both ends sit in pockets.
    Pockets,
}

impl Family {
    /// The family of workspace `index`.
    pub fn of_workspace(index: usize) -> Family {
        [Family::Wall, Family::BugTrap, Family::Maze, Family::Pockets][index % 4]
    }

    /// Its name in docs and tables.
    pub fn name(self) -> &'static str {
        match self {
            Family::Wall => "wall",
            Family::BugTrap => "bug-trap",
            Family::Maze => "maze",
            Family::Pockets => "pockets",
        }
    }
}

/// An axis-aligned box of positions where one end of a scenario goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Region {
    /// Lower corner (x, y, z; z unused in 2D).
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}

impl Region {
    fn new(min: [f64; 3], max: [f64; 3]) -> Region {
        Region { min, max }
    }

    /// Whether a position (2 or 3 coordinates) lies inside.
    pub fn contains(&self, p: &[f64]) -> bool {
        p.iter()
            .enumerate()
            .all(|(k, &x)| x >= self.min[k] && x <= self.max[k])
    }
}

/// A hard layout: its obstacles and the two regions its scenarios join.
#[derive(Clone, Debug)]
pub struct HardLayout {
    /// The family.
    pub family: Family,
    /// Walls, traps and clutter.
    pub obstacles: Vec<Obstacle>,
    /// Start in one, goal in the other (which is which is drawn per scenario).
    pub regions: [Region; 2],
}

/// The narrowest opening the robot fits through with some room: gaps are
/// drawn as 1.3–2.5 times this.
pub fn robot_width(robot: &Robot) -> f64 {
    match robot {
        Robot::Point2d | Robot::Point3d => 0.8,
        Robot::Rigid2d(r) => (2.0 * r.half_extents[0].min(r.half_extents[1])).max(0.8),
        Robot::Snake2d(s) => (2.0 * s.link_width).max(0.8),
    }
}

/// The side of a trap's or pocket's inside, room for the robot to turn.
fn trap_inside(robot: &Robot) -> f64 {
    match robot {
        Robot::Point2d | Robot::Point3d => 6.0,
        Robot::Rigid2d(r) => (2.0 * r.half_extents[0].max(r.half_extents[1]) + 3.0).max(6.0),
        Robot::Snake2d(s) => (1.5 * s.link_length + 5.0).max(8.0),
    }
}

/// Draws the hard layout of workspace `index` (family `index % 4`) for a
/// robot, with `clutter` random obstacles from `clutter_obstacles`.
pub fn hard_layout(
    robot: &Robot,
    index: usize,
    rng: &mut ChaCha8Rng,
    clutter_obstacles: impl FnOnce(&mut ChaCha8Rng) -> Vec<Obstacle>,
) -> HardLayout {
    let family = Family::of_workspace(index);
    let gap = |rng: &mut ChaCha8Rng| robot_width(robot) * (1.3 + 1.2 * rng.random::<f64>());
    let three_d = robot.workspace_dims() == 3;
    let (mut obstacles, regions) = match (family, three_d) {
        (Family::Wall, false) => wall_2d(rng, &gap),
        (Family::Wall, true) => wall_3d(rng, &gap),
        (Family::BugTrap, _) => bug_trap(rng, trap_inside(robot), three_d),
        (Family::Maze, false) => maze_2d(rng, &gap),
        (Family::Maze, true) => double_wall_3d(rng, &gap),
        (Family::Pockets, _) => pockets(rng, trap_inside(robot), three_d),
    };
    obstacles.extend(clutter_obstacles(rng));
    HardLayout {
        family,
        obstacles,
        regions,
    }
}

/// An axis-aligned 2D box from its corners.
fn box2(min: [f64; 2], max: [f64; 2]) -> Option<Obstacle> {
    let h = [(max[0] - min[0]) / 2.0, (max[1] - min[1]) / 2.0];
    (h[0] > 1e-3 && h[1] > 1e-3).then_some(Obstacle::Box2d {
        center: [(min[0] + max[0]) / 2.0, (min[1] + max[1]) / 2.0],
        half_extents: h,
        angle: 0.0,
    })
}

/// An axis-aligned 3D box from its corners.
fn box3(min: [f64; 3], max: [f64; 3]) -> Option<Obstacle> {
    let h = [0, 1, 2].map(|k| (max[k] - min[k]) / 2.0);
    h.iter().all(|&x| x > 1e-3).then_some(Obstacle::Box3d {
        center: [0, 1, 2].map(|k| (min[k] + max[k]) / 2.0),
        half_extents: h,
        rotation: [0.0; 3],
    })
}

const S: f64 = WORKSPACE_SIZE;

/// The two sides of a wall at `x` (a margin of one wall's thickness off it).
fn sides(x: f64) -> [Region; 2] {
    [
        Region::new([0.0, 0.0, 0.0], [x - 2.0 * WALL, S, S]),
        Region::new([x + 2.0 * WALL, 0.0, 0.0], [S, S, S]),
    ]
}

/// Splits `[0, S]` into `k` bands and puts one gap in each: the solid spans
/// between the gaps.
fn spans_with_gaps(
    rng: &mut ChaCha8Rng,
    k: usize,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> Vec<[f64; 2]> {
    let mut solid = Vec::new();
    let mut from = 0.0;
    for j in 0..k {
        let (_, _, g, c) = gap_in_band(rng, j, k, gap);
        solid.push([from, c - g / 2.0]);
        from = c + g / 2.0;
    }
    solid.push([from, S]);
    solid
}

/// Band `j` of `k` across the workspace, `[lo, hi]`, a gap width `g` drawn
/// for it, and the gap's centre `c`, at least 1 from the band's ends.
fn gap_in_band(
    rng: &mut ChaCha8Rng,
    j: usize,
    k: usize,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> (f64, f64, f64, f64) {
    let (lo, hi) = (S * j as f64 / k as f64, S * (j + 1) as f64 / k as f64);
    let g = gap(rng);
    let c = lo + g / 2.0 + 1.0 + (hi - lo - g - 2.0).max(0.0) * rng.random::<f64>();
    (lo, hi, g, c)
}

fn wall_2d(
    rng: &mut ChaCha8Rng,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> (Vec<Obstacle>, [Region; 2]) {
    let x = 12.0 + 8.0 * rng.random::<f64>();
    let k = 1 + (rng.random::<f64>() * 3.0) as usize;
    let obstacles = spans_with_gaps(rng, k.min(3), gap)
        .into_iter()
        .filter_map(|[y0, y1]| box2([x - WALL / 2.0, y0], [x + WALL / 2.0, y1]))
        .collect();
    (obstacles, sides(x))
}

/// A wall at `x` across the 3D workspace, with one square window in each of
/// `k` bands along y, at a random height.
fn wall_at_3d(
    rng: &mut ChaCha8Rng,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
    x: f64,
    k: usize,
) -> Vec<Obstacle> {
    let mut out = Vec::new();
    let (x0, x1) = (x - WALL / 2.0, x + WALL / 2.0);
    for j in 0..k {
        let (lo, hi, g, yc) = gap_in_band(rng, j, k, gap);
        let zc = g / 2.0 + 1.0 + (S - g - 2.0) * rng.random::<f64>();
        let (ya, yb, za, zb) = (yc - g / 2.0, yc + g / 2.0, zc - g / 2.0, zc + g / 2.0);
        out.extend(box3([x0, lo, 0.0], [x1, ya, S]));
        out.extend(box3([x0, yb, 0.0], [x1, hi, S]));
        out.extend(box3([x0, ya, 0.0], [x1, yb, za]));
        out.extend(box3([x0, ya, zb], [x1, yb, S]));
    }
    out
}

fn wall_3d(
    rng: &mut ChaCha8Rng,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> (Vec<Obstacle>, [Region; 2]) {
    let x = 12.0 + 8.0 * rng.random::<f64>();
    let k = 1 + ((rng.random::<f64>() * 3.0) as usize).min(2);
    (wall_at_3d(rng, gap, x, k), sides(x))
}

/// Two walls a third of the way in, one window each, out of line.
fn double_wall_3d(
    rng: &mut ChaCha8Rng,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> (Vec<Obstacle>, [Region; 2]) {
    let (a, b) = (
        10.0 + 2.0 * rng.random::<f64>(),
        20.0 + 2.0 * rng.random::<f64>(),
    );
    let mut obstacles = wall_at_3d(rng, gap, a, 1);
    obstacles.extend(wall_at_3d(rng, gap, b, 1));
    let regions = [sides(a)[0], sides(b)[1]];
    (obstacles, regions)
}

/// A U of three walls (3D: an open box of five) around a square inside of
/// side `inside`, open on the side away from the workspace's centre line;
/// one end goes inside it, the other beyond its closed side.
fn u_walls(corner: [f64; 3], inside: f64, open_left: bool, three_d: bool) -> Vec<Obstacle> {
    let [x, y, z] = corner;
    let (xo, yo) = (x + inside + WALL, y + inside + WALL);
    let mut out = Vec::new();
    // Closed side: right when open on the left, and the other way round.
    let closed_x = if open_left {
        [xo, xo + WALL]
    } else {
        [x - WALL, x]
    };
    if three_d {
        let (zo, zt) = (z + inside + WALL, z + inside + 2.0 * WALL);
        out.extend(box3(
            [closed_x[0], y - WALL, z - WALL],
            [closed_x[1], yo, zt],
        ));
        out.extend(box3([x - WALL, y - WALL, z - WALL], [xo + WALL, y, zt]));
        out.extend(box3([x - WALL, yo - WALL, z - WALL], [xo + WALL, yo, zt]));
        out.extend(box3([x - WALL, y, z - WALL], [xo + WALL, yo - WALL, z]));
        out.extend(box3([x - WALL, y, zo], [xo + WALL, yo - WALL, zt]));
    } else {
        out.extend(box2([closed_x[0], y - WALL], [closed_x[1], yo]));
        out.extend(box2([x - WALL, y - WALL], [xo + WALL, y]));
        out.extend(box2([x - WALL, yo - WALL], [xo + WALL, yo]));
    }
    out
}

/// The inside of a U drawn by [`u_walls`], shrunk by a margin.
fn u_inside(corner: [f64; 3], inside: f64, three_d: bool) -> Region {
    let m = 0.5;
    let [x, y, z] = corner;
    let z_range = if three_d {
        [z + m, z + inside - m]
    } else {
        [0.0, S]
    };
    Region::new(
        [x + m, y + m, z_range[0]],
        [x + inside - m, y + inside - WALL - m, z_range[1]],
    )
}

fn bug_trap(rng: &mut ChaCha8Rng, inside: f64, three_d: bool) -> (Vec<Obstacle>, [Region; 2]) {
    let room = S - inside - 4.0 * WALL;
    let y = 2.0 * WALL + room * rng.random::<f64>();
    let z = if three_d {
        2.0 * WALL + room * rng.random::<f64>()
    } else {
        0.0
    };
    // The trap sits on the left, open to the left wall of the workspace's
    // side away from the other end: to leave it, go out and round.
    let corner = [2.0 * WALL + 2.0, y, z];
    let obstacles = u_walls(corner, inside, true, three_d);
    let beyond = corner[0] + inside + 3.0 * WALL;
    let goal_side = Region::new([beyond + 2.0, 0.0, 0.0], [S, S, S]);
    (obstacles, [u_inside(corner, inside, three_d), goal_side])
}

fn pockets(rng: &mut ChaCha8Rng, inside: f64, three_d: bool) -> (Vec<Obstacle>, [Region; 2]) {
    let room = S - inside - 4.0 * WALL;
    let mut obstacles = Vec::new();
    let mut insides = Vec::new();
    // Left and right pockets open towards the outer walls; a third in the
    // middle band open to the left.
    for (k, x) in [
        2.0 * WALL + 1.0,
        S - inside - 3.0 * WALL - 1.0,
        S / 2.0 - inside / 2.0,
    ]
    .into_iter()
    .enumerate()
    {
        let y = 2.0 * WALL + room * rng.random::<f64>();
        let z = if three_d {
            2.0 * WALL + room * rng.random::<f64>()
        } else {
            0.0
        };
        let corner = [x, y, z];
        let open_left = k != 1;
        obstacles.extend(u_walls(corner, inside, open_left, three_d));
        insides.push(u_inside(corner, inside, three_d));
    }
    // The middle pocket may overlap the others' walls; the two ends use the
    // outer pockets, which never do.
    (obstacles, [insides[0], insides[1]])
}

/// A 4 × 4 grid of cells with walls between them; the walls on a random
/// spanning tree of the cells each get a door of the gap's width.
fn maze_2d(
    rng: &mut ChaCha8Rng,
    gap: &dyn Fn(&mut ChaCha8Rng) -> f64,
) -> (Vec<Obstacle>, [Region; 2]) {
    const N: usize = 4;
    let cell = S / N as f64;
    // Randomised depth-first search over the cells.
    let mut visited = [[false; N]; N];
    let mut open = std::collections::HashSet::new();
    let mut stack = vec![(0usize, 0usize)];
    visited[0][0] = true;
    while let Some(&(i, j)) = stack.last() {
        let mut next = Vec::new();
        if i > 0 && !visited[i - 1][j] {
            next.push((i - 1, j));
        }
        if i + 1 < N && !visited[i + 1][j] {
            next.push((i + 1, j));
        }
        if j > 0 && !visited[i][j - 1] {
            next.push((i, j - 1));
        }
        if j + 1 < N && !visited[i][j + 1] {
            next.push((i, j + 1));
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next[((rng.random::<f64>() * next.len() as f64) as usize).min(next.len() - 1)];
        visited[a][b] = true;
        open.insert(((i, j).min((a, b)), (i, j).max((a, b))));
        stack.push((a, b));
    }
    let mut obstacles = Vec::new();
    let h = WALL / 2.0;
    // Vertical walls between (i, j) and (i + 1, j), horizontal ones between
    // (i, j) and (i, j + 1); a wall on the tree has a door.
    for i in 0..N {
        for j in 0..N {
            for (di, dj) in [(1, 0), (0, 1)] {
                let (a, b) = (i + di, j + dj);
                if a >= N || b >= N {
                    continue;
                }
                let vertical = di == 1;
                let at = (if vertical { a } else { b }) as f64 * cell;
                let (lo, hi) = if vertical {
                    (j as f64 * cell, (j + 1) as f64 * cell)
                } else {
                    (i as f64 * cell, (i + 1) as f64 * cell)
                };
                let spans = if open.contains(&((i, j), (a, b))) {
                    let g = gap(rng);
                    let c =
                        lo + g / 2.0 + h + (hi - lo - g - 2.0 * h).max(0.0) * rng.random::<f64>();
                    vec![[lo - h, c - g / 2.0], [c + g / 2.0, hi + h]]
                } else {
                    vec![[lo - h, hi + h]]
                };
                for [p, q] in spans {
                    let b = if vertical {
                        box2([at - h, p.max(0.0)], [at + h, q.min(S)])
                    } else {
                        box2([p.max(0.0), at - h], [q.min(S), at + h])
                    };
                    obstacles.extend(b);
                }
            }
        }
    }
    let corner = |i: usize, j: usize| {
        Region::new(
            [i as f64 * cell + 1.0, j as f64 * cell + 1.0, 0.0],
            [(i + 1) as f64 * cell - 1.0, (j + 1) as f64 * cell - 1.0, S],
        )
    };
    (obstacles, [corner(0, 0), corner(N - 1, N - 1)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::Env;
    use rand::SeedableRng;

    #[test]
    fn every_family_gives_obstacles_and_two_disjoint_regions_in_the_workspace() {
        for env in Env::ALL {
            let robot = env.robot();
            for index in 0..8 {
                let mut rng = ChaCha8Rng::seed_from_u64(index as u64);
                let l = hard_layout(&robot, index, &mut rng, |_| Vec::new());
                assert_eq!(l.family, Family::of_workspace(index));
                assert!(l.obstacles.len() >= 2, "{env:?} {:?}", l.family);
                for r in &l.regions {
                    for k in 0..robot.workspace_dims() {
                        assert!(r.min[k] < r.max[k], "{env:?} {:?} {r:?}", l.family);
                        assert!(r.min[k] >= 0.0 && r.max[k] <= S, "{env:?} {r:?}");
                    }
                }
                let [a, b] = l.regions;
                let apart =
                    (0..robot.workspace_dims()).any(|k| a.max[k] < b.min[k] || b.max[k] < a.min[k]);
                assert!(apart, "{env:?} {:?}: {a:?} {b:?}", l.family);
            }
        }
    }

    #[test]
    fn gaps_scale_with_the_robot() {
        assert!(robot_width(&Env::Rigid.robot()) >= robot_width(&Env::TwoD.robot()));
        assert!(trap_inside(&Env::Snake.robot()) > trap_inside(&Env::TwoD.robot()));
    }

    #[test]
    fn a_2d_wall_is_solid_except_for_its_gaps() {
        let robot = Env::TwoD.robot();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let l = hard_layout(&robot, 0, &mut rng, |_| Vec::new());
        assert_eq!(l.family, Family::Wall);
        // The wall's pieces cover [0, S] in y but for 1–3 gaps, each at
        // least 1.3 robot widths.
        let mut spans: Vec<[f64; 2]> = l
            .obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Box2d {
                    center,
                    half_extents,
                    ..
                } => [center[1] - half_extents[1], center[1] + half_extents[1]],
                _ => unreachable!("walls are boxes"),
            })
            .collect();
        spans.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let gaps: Vec<f64> = spans.windows(2).map(|w| w[1][0] - w[0][1]).collect();
        assert!((1..=3).contains(&gaps.len()), "{gaps:?}");
        for g in gaps {
            assert!(g >= 1.3 * robot_width(&robot) - 1e-9, "{g}");
        }
    }
}

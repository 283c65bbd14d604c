//! A rapidly-exploring random tree (LaValle) over a 2-D obstacle map that uses a
//! [`LocalPlanner`] (SUPCI) for every extension: the nonholonomic system is steered between
//! tree nodes, and a connection is kept only if its executed trajectory stays free.

use crate::error::{invalid, SteerError};
use crate::local::{LocalPath, LocalPlanner};
use crate::word::FlowWord;
use rand::{Rng, SeedableRng};
use serde::Serialize;

/// An obstacle in the plane of the first two state coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Obstacle {
    /// A disc.
    Circle {
        /// Centre x.
        cx: f64,
        /// Centre y.
        cy: f64,
        /// Radius.
        r: f64,
    },
    /// An axis-aligned rectangle [x0, x1] × [y0, y1].
    Rect {
        /// Left.
        x0: f64,
        /// Bottom.
        y0: f64,
        /// Right.
        x1: f64,
        /// Top.
        y1: f64,
    },
}

/// A rectangular world with obstacles; a point is free when it is inside the bounds and at
/// least `clearance` from every obstacle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleMap {
    /// (x_min, x_max, y_min, y_max).
    pub bounds: [f64; 4],
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Required distance from obstacles (e.g. half the car's width).
    pub clearance: f64,
}

impl ObstacleMap {
    /// Whether (x, y) is free.
    pub fn free(&self, x: f64, y: f64) -> bool {
        let [x0, x1, y0, y1] = self.bounds;
        if x.is_nan() || y.is_nan() || x < x0 || x > x1 || y < y0 || y > y1 {
            return false;
        }
        let c = self.clearance;
        self.obstacles.iter().all(|o| match *o {
            Obstacle::Circle { cx, cy, r } => ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() > r + c,
            Obstacle::Rect { x0, y0, x1, y1 } => {
                let dx = (x0 - x).max(0.0).max(x - x1);
                let dy = (y0 - y).max(0.0).max(y - y1);
                (dx * dx + dy * dy).sqrt() > c
            }
        })
    }

    /// Whether every state of a trajectory is free (first two coordinates).
    pub fn path_free(&self, samples: &[Vec<f64>]) -> bool {
        samples
            .iter()
            .all(|s| s.len() >= 2 && self.free(s[0], s[1]))
    }
}

/// RRT settings.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtOptions {
    /// Give up after this many extension attempts.
    pub max_attempts: usize,
    /// Largest state-space distance of one extension.
    pub step: f64,
    /// Probability of sampling the goal.
    pub goal_bias: f64,
    /// Accept the goal when a node lands this close.
    pub goal_tol: f64,
    /// Sampling range of every state coordinate beyond the first two (x, y come from the
    /// map's bounds).
    pub ranges: Vec<(f64, f64)>,
    /// Random seed (the result is reproducible).
    pub seed: u64,
}

/// A path found by the RRT.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RrtPath {
    /// Tree nodes from start to goal.
    pub nodes: Vec<Vec<f64>>,
    /// The executed trajectory through them.
    pub samples: Vec<Vec<f64>>,
    /// The input schedule.
    pub word: FlowWord,
    /// Nodes in the tree when the goal was reached.
    pub tree_size: usize,
    /// Every tree edge as (parent state, child state), for drawing.
    pub edges: Vec<(Vec<f64>, Vec<f64>)>,
}

struct Node {
    x: Vec<f64>,
    parent: Option<usize>,
    edge: Option<LocalPath>,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Grow a tree from `start` until a node lands within `goal_tol` of `goal`.
pub fn rrt<P: LocalPlanner>(
    planner: &P,
    map: &ObstacleMap,
    start: &[f64],
    goal: &[f64],
    opts: &RrtOptions,
) -> Result<RrtPath, SteerError> {
    let n = planner.dim();
    if start.len() != n || goal.len() != n || n < 2 {
        return Err(invalid(
            format!("start/goal of lengths {}/{}", start.len(), goal.len()),
            format!("{n} values each (n ≥ 2)"),
        ));
    }
    if opts.ranges.len() != n - 2 {
        return Err(invalid(
            format!("{} sampling ranges", opts.ranges.len()),
            format!("{} (one per state beyond x, y)", n - 2),
        ));
    }
    let [bx0, bx1, by0, by1] = map.bounds;
    let ordered = |a: f64, b: f64| a.partial_cmp(&b) == Some(std::cmp::Ordering::Less);
    if opts.ranges.iter().any(|&(a, b)| !ordered(a, b)) || !ordered(bx0, bx1) || !ordered(by0, by1)
    {
        return Err(invalid(
            format!("sampling ranges {:?}, bounds {:?}", opts.ranges, map.bounds),
            "low < high for every range",
        ));
    }
    if !map.free(start[0], start[1]) || !map.free(goal[0], goal[1]) {
        return Err(invalid(
            "start or goal inside an obstacle",
            "free start and goal",
        ));
    }
    let mut rng = rand::rngs::StdRng::seed_from_u64(opts.seed);
    let mut tree = vec![Node {
        x: start.to_vec(),
        parent: None,
        edge: None,
    }];
    for _ in 0..opts.max_attempts {
        let sample: Vec<f64> = if rng.gen::<f64>() < opts.goal_bias {
            goal.to_vec()
        } else {
            let mut s = vec![rng.gen_range(bx0..bx1), rng.gen_range(by0..by1)];
            s.extend(opts.ranges.iter().map(|&(a, b)| rng.gen_range(a..b)));
            s
        };
        let (near, d) = tree
            .iter()
            .enumerate()
            .map(|(i, node)| (i, dist(&node.x, &sample)))
            .fold(
                (0, f64::INFINITY),
                |acc, v| if v.1 < acc.1 { v } else { acc },
            );
        if d < 1e-9 {
            continue;
        }
        let f = (opts.step / d).min(1.0);
        let from = tree[near].x.clone();
        let target: Vec<f64> = from
            .iter()
            .zip(&sample)
            .map(|(a, b)| a + f * (b - a))
            .collect();
        if !map.free(target[0], target[1]) {
            continue;
        }
        let Ok(edge) = planner.connect(&from, &target) else {
            continue;
        };
        if !map.path_free(&edge.samples) {
            continue;
        }
        let reached = edge.reached.clone();
        tree.push(Node {
            x: reached.clone(),
            parent: Some(near),
            edge: Some(edge),
        });
        if dist(&reached, goal) < opts.goal_tol {
            return Ok(extract(&tree, tree.len() - 1));
        }
    }
    Err(SteerError::NoPath(format!(
        "RRT: no path within {} attempts ({} nodes)",
        opts.max_attempts,
        tree.len()
    )))
}

fn extract(tree: &[Node], last: usize) -> RrtPath {
    let mut chain = vec![last];
    while let Some(p) = tree[*chain.last().unwrap_or(&0)].parent {
        chain.push(p);
    }
    chain.reverse();
    let mut nodes = Vec::new();
    let mut samples: Vec<Vec<f64>> = Vec::new();
    let mut word = FlowWord::new();
    for &i in &chain {
        nodes.push(tree[i].x.clone());
        if let Some(e) = &tree[i].edge {
            let skip = usize::from(!samples.is_empty());
            samples.extend(e.samples.iter().skip(skip).cloned());
            word.extend(&e.word);
        }
    }
    let edges = tree
        .iter()
        .filter_map(|nd| nd.parent.map(|p| (tree[p].x.clone(), nd.x.clone())))
        .collect();
    RrtPath {
        nodes,
        samples,
        word,
        tree_size: tree.len(),
        edges,
    }
}

/// The example problem of `examples/rrt_car.rs`: the car (l = 0.6) from (0,0,0,0) to (4,0,0,0)
/// past a disc of radius 0.6 at (2, 0) that blocks the straight line, SUPCI (≤ 4 passes,
/// tolerance 0.02, critical distance 0.5) as local planner.
#[allow(clippy::type_complexity)]
pub fn example_car_problem() -> Result<
    (
        ObstacleMap,
        Vec<f64>,
        Vec<f64>,
        RrtOptions,
        crate::local::SupciPlanner<crate::system::Model>,
    ),
    SteerError,
> {
    let map = ObstacleMap {
        bounds: [-1.5, 6.0, -2.5, 2.5],
        obstacles: vec![Obstacle::Circle {
            cx: 2.0,
            cy: 0.0,
            r: 0.6,
        }],
        clearance: 0.1,
    };
    let opts = RrtOptions {
        max_attempts: 400,
        step: 0.5,
        goal_bias: 0.2,
        goal_tol: 0.05,
        ranges: vec![(-0.6, 0.6), (-0.1, 0.1)],
        seed: 7,
    };
    let planner = crate::local::SupciPlanner {
        sys: crate::system::Model::car(0.6)?,
        opts: crate::supci::SteerOptions {
            max_iter: 4,
            tol: 0.02,
            critical_distance: Some(0.5),
            exec: crate::exec::ExecOptions {
                rtol: 1e-9,
                atol: 1e-9,
                keep_samples: true,
            },
            ..Default::default()
        },
    };
    Ok((map, vec![0.0; 4], vec![4.0, 0.0, 0.0, 0.0], opts, planner))
}

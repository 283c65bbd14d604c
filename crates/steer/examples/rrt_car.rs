//! An RRT for the car around obstacles with SUPCI as its local planner.
//! `cargo run -p steer --release --example rrt_car [OUT.svg]`
#![allow(clippy::unwrap_used, clippy::expect_used)]

use steer::rrt::{rrt, Obstacle};

fn main() {
    let (map, start, goal, opts, planner) = steer::rrt::example_car_problem().unwrap();
    let t = std::time::Instant::now();
    let path = rrt(&planner, &map, &start, &goal, &opts).unwrap();
    println!(
        "RRT: {} nodes in the tree, {} on the path, {} flows, {} samples, {:.1} ms",
        path.tree_size,
        path.nodes.len(),
        path.word.len(),
        path.samples.len(),
        t.elapsed().as_secs_f64() * 1e3
    );
    for n in &path.nodes {
        println!(
            "  node ({:.3}, {:.3}, {:.3}, {:.3})",
            n[0], n[1], n[2], n[3]
        );
    }
    if let Some(out) = std::env::args().nth(1) {
        let [x0, x1, y0, y1] = map.bounds;
        let s = 100.0;
        let px = |x: f64| (x - x0) * s;
        let py = |y: f64| (y1 - y) * s;
        let mut svg = format!(
            "<svg xmlns='http://www.w3.org/2000/svg' width='{}' height='{}'>\n",
            (x1 - x0) * s,
            (y1 - y0) * s
        );
        for o in &map.obstacles {
            if let Obstacle::Circle { cx, cy, r } = o {
                svg += &format!(
                    "<circle cx='{}' cy='{}' r='{}' fill='#bbb'/>\n",
                    px(*cx),
                    py(*cy),
                    r * s
                );
            }
        }
        for (a, b) in &path.edges {
            svg += &format!(
                "<line x1='{}' y1='{}' x2='{}' y2='{}' stroke='#cde' />\n",
                px(a[0]),
                py(a[1]),
                px(b[0]),
                py(b[1])
            );
        }
        let pts: Vec<String> = path
            .samples
            .iter()
            .map(|p| format!("{:.2},{:.2}", px(p[0]), py(p[1])))
            .collect();
        svg += &format!(
            "<polyline points='{}' fill='none' stroke='#c22' stroke-width='2'/>\n</svg>\n",
            pts.join(" ")
        );
        let tmp = format!("{out}.tmp");
        std::fs::write(&tmp, svg).unwrap();
        std::fs::rename(&tmp, &out).unwrap();
        println!("wrote {out}");
    }
}

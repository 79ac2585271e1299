//! Auto-layout of one machine, layered (after Sugiyama): states in
//! columns by their distance from the initial state, transitions leading
//! away from it flowing left to right, few crossings.
//!
//! 1. Each state's column is its distance in transitions from the initial
//!    state (breadth first; what the initial state does not reach starts
//!    its own search at column 0). So a transition to a state met for the
//!    first time goes one column right; the others go back toward the
//!    start, or stay in their column. A machine stays about as wide as
//!    its longest shortest path, however many cycles it has.
//! 2. A transition spanning several columns gets a waypoint in each
//!    column between, so the ordering sees it.
//! 3. Within the columns, states are ordered by the barycentre of their
//!    neighbours, sweeping right and left; the order with the fewest
//!    crossings between adjacent columns is kept.
//! 4. Positions: columns [`COLUMN_GAP`] apart, states stacked in a column
//!    by their height (a node grows with its transitions), each column
//!    centred on the same line; a column too tall for the machine's size
//!    is split in several side by side.

use std::collections::HashMap;

use crate::model::Machine;

/// Horizontal distance between the left edges of two columns.
pub const COLUMN_GAP: f64 = 340.0;
/// Vertical room around a state.
const ROW_GAP: f64 = 40.0;
/// Height of a waypoint's lane.
const WAYPOINT: f64 = 24.0;
/// How many barycentre sweeps (each: right then left).
const SWEEPS: usize = 12;

/// Rough height of a state's node on the graph: its header, a body line
/// and a row per transition leaving it.
fn node_height(outgoing: usize) -> f64 {
    86.0 + 22.0 * outgoing as f64
}

/// A node of the layered graph: a state, or a waypoint of a long edge.
#[derive(Debug, Clone, Copy)]
struct Node {
    height: f64,
    /// The state it is (waypoints have none).
    state: Option<usize>,
}

/// New positions for every state of `m`, in state order, whole numbers.
pub fn layered(m: &Machine) -> Vec<(String, [f64; 2])> {
    let n = m.states.len();
    if n == 0 {
        return Vec::new();
    }
    let index: HashMap<&str, usize> = m
        .states
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name.as_str(), i))
        .collect();
    let mut outgoing = vec![0usize; n];
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for t in &m.transitions {
        if let (Some(&a), Some(&b)) = (index.get(t.from.as_str()), index.get(t.to.as_str())) {
            outgoing[a] += 1;
            if a != b {
                edges.push((a, b));
            }
        }
    }
    let start = index.get(m.initial.as_str()).copied().unwrap_or(0);
    let (column, discovery) = distances(n, &edges, start);
    // For ordering, every transition between columns runs left to right
    // (those going back toward the start are turned round); transitions
    // within a column do not take part.
    let mut dag: Vec<(usize, usize)> = edges
        .iter()
        .filter(|(a, b)| column[*a] != column[*b])
        .map(|&(a, b)| {
            if column[a] < column[b] {
                (a, b)
            } else {
                (b, a)
            }
        })
        .collect();
    dag.sort_unstable();
    dag.dedup();
    // Nodes: the states, then waypoints; edges between adjacent columns.
    let mut nodes: Vec<Node> = (0..n)
        .map(|i| Node {
            height: node_height(outgoing[i]),
            state: Some(i),
        })
        .collect();
    let mut col: Vec<usize> = column.clone();
    let mut links: Vec<(usize, usize)> = Vec::new();
    for &(a, b) in &dag {
        let mut prev = a;
        for c in column[a] + 1..column[b] {
            nodes.push(Node {
                height: WAYPOINT,
                state: None,
            });
            col.push(c);
            let w = nodes.len() - 1;
            links.push((prev, w));
            prev = w;
        }
        links.push((prev, b));
    }
    let width = col.iter().max().copied().unwrap_or(0) + 1;
    let mut layers: Vec<Vec<usize>> = vec![Vec::new(); width];
    // First order: the search's discovery order, waypoints after.
    let mut first: Vec<usize> = (0..nodes.len()).collect();
    first.sort_by_key(|&v| nodes[v].state.map_or(n + v, |s| discovery[s]));
    for v in first {
        layers[col[v]].push(v);
    }
    let layers = order(&layers, &links, nodes.len());
    place(m, &nodes, &layers)
}

/// Each state's column: its distance in transitions from `start` (a
/// breadth-first search), then from each state not reached, in order, for
/// what `start` does not reach. And each state's discovery rank.
fn distances(n: usize, edges: &[(usize, usize)], start: usize) -> (Vec<usize>, Vec<usize>) {
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for &(a, b) in edges {
        adj[a].push(b);
    }
    let mut column = vec![usize::MAX; n];
    let mut discovery = vec![usize::MAX; n];
    let mut rank = 0;
    for root in std::iter::once(start).chain(0..n) {
        if column[root] != usize::MAX {
            continue;
        }
        column[root] = 0;
        discovery[root] = rank;
        rank += 1;
        let mut queue = std::collections::VecDeque::from([root]);
        while let Some(v) = queue.pop_front() {
            for &w in &adj[v] {
                if column[w] == usize::MAX {
                    column[w] = column[v] + 1;
                    discovery[w] = rank;
                    rank += 1;
                    queue.push_back(w);
                }
            }
        }
    }
    (column, discovery)
}

/// Crossings between two adjacent layers' links, given each node's rank
/// in its layer.
fn crossings_between(pairs: &mut [(usize, usize)]) -> usize {
    // Links as (rank on the left, rank on the right), sorted by the left:
    // every inversion on the right is a crossing.
    pairs.sort_unstable();
    let mut count = 0;
    for i in 0..pairs.len() {
        for j in i + 1..pairs.len() {
            if pairs[i].0 != pairs[j].0 && pairs[j].1 < pairs[i].1 {
                count += 1;
            }
        }
    }
    count
}

fn total_crossings(
    layers: &[Vec<usize>],
    links: &[(usize, usize)],
    rank: &[usize],
    col: &[usize],
) -> usize {
    let mut by_layer: Vec<Vec<(usize, usize)>> = vec![Vec::new(); layers.len()];
    for &(a, b) in links {
        by_layer[col[a]].push((rank[a], rank[b]));
    }
    by_layer.iter_mut().map(|p| crossings_between(p)).sum()
}

/// Barycentre ordering within the layers; the best order seen.
fn order(layers: &[Vec<usize>], links: &[(usize, usize)], count: usize) -> Vec<Vec<usize>> {
    let mut col = vec![0usize; count];
    for (c, l) in layers.iter().enumerate() {
        for &v in l {
            col[v] = c;
        }
    }
    let mut preds: Vec<Vec<usize>> = vec![Vec::new(); count];
    let mut succs: Vec<Vec<usize>> = vec![Vec::new(); count];
    for &(a, b) in links {
        succs[a].push(b);
        preds[b].push(a);
    }
    let ranks = |layers: &[Vec<usize>]| {
        let mut rank = vec![0usize; count];
        for l in layers {
            for (i, &v) in l.iter().enumerate() {
                rank[v] = i;
            }
        }
        rank
    };
    let mut now = layers.to_vec();
    let mut rank = ranks(&now);
    let mut best = (total_crossings(&now, links, &rank, &col), now.clone());
    for sweep in 0..SWEEPS {
        let rightwards = sweep % 2 == 0;
        let cols: Vec<usize> = if rightwards {
            (1..now.len()).collect()
        } else {
            (0..now.len().saturating_sub(1)).rev().collect()
        };
        for c in cols {
            let neighbours = if rightwards { &preds } else { &succs };
            let mut keyed: Vec<(f64, usize, usize)> = now[c]
                .iter()
                .enumerate()
                .map(|(i, &v)| {
                    let ns = &neighbours[v];
                    let bary = if ns.is_empty() {
                        i as f64
                    } else {
                        ns.iter().map(|&u| rank[u] as f64).sum::<f64>() / ns.len() as f64
                    };
                    (bary, i, v)
                })
                .collect();
            keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            now[c] = keyed.into_iter().map(|(_, _, v)| v).collect();
            for (i, &v) in now[c].iter().enumerate() {
                rank[v] = i;
            }
        }
        let x = total_crossings(&now, links, &rank, &col);
        if x < best.0 {
            best = (x, now.clone());
        }
    }
    best.1
}

/// Columns left to right, each stacked top-down and centred on y = 0. A
/// column of more than [`max_rows`] nodes is split into several side by
/// side (in its order, top to bottom then the next), so that a big machine
/// is not a few very tall columns.
fn place(m: &Machine, nodes: &[Node], layers: &[Vec<usize>]) -> Vec<(String, [f64; 2])> {
    let mut pos = vec![[0.0f64; 2]; m.states.len()];
    let rows = max_rows(m.states.len());
    let mut x = 0.0;
    for layer in layers {
        let states = layer.iter().filter(|&&v| nodes[v].state.is_some()).count();
        let split = states.div_ceil(rows).max(1);
        let per = layer.len().div_ceil(split).max(1);
        for part in layer.chunks(per) {
            let total: f64 = part.iter().map(|&v| nodes[v].height + ROW_GAP).sum();
            let mut y = -total / 2.0;
            for &v in part {
                if let Some(s) = nodes[v].state {
                    pos[s] = [x, y.round()];
                }
                y += nodes[v].height + ROW_GAP;
            }
            x += COLUMN_GAP;
        }
    }
    m.states
        .iter()
        .zip(pos)
        .map(|(s, p)| (s.name.clone(), p))
        .collect()
}

/// The most nodes stacked in one column for a machine of `n` states:
/// about 1.5 √n (a 200-state machine: 21).
fn max_rows(n: usize) -> usize {
    (((n as f64).sqrt() * 1.5).ceil() as usize).max(8)
}

/// Crossings of the transitions drawn as straight lines between the
/// states' positions (the right edge of the source, the left edge of the
/// target): a measure of a layout, for tests and benches.
pub fn crossings(m: &Machine, pos: impl Fn(&str) -> Option<[f64; 2]>) -> usize {
    let segs: Vec<([f64; 2], [f64; 2], &str, &str)> = m
        .transitions
        .iter()
        .filter(|t| t.from != t.to)
        .filter_map(|t| {
            let a = pos(&t.from)?;
            let b = pos(&t.to)?;
            Some((
                [a[0] + 220.0, a[1] + 40.0],
                [b[0], b[1] + 20.0],
                t.from.as_str(),
                t.to.as_str(),
            ))
        })
        .collect();
    let mut count = 0;
    for i in 0..segs.len() {
        for j in i + 1..segs.len() {
            let (a, b) = (&segs[i], &segs[j]);
            // Transitions sharing a state meet there; that is no crossing.
            if a.2 == b.2 || a.2 == b.3 || a.3 == b.2 || a.3 == b.3 {
                continue;
            }
            if cross(a.0, a.1, b.0, b.1) {
                count += 1;
            }
        }
    }
    count
}

fn cross(p1: [f64; 2], p2: [f64; 2], q1: [f64; 2], q2: [f64; 2]) -> bool {
    let side = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| {
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    };
    let d1 = side(q1, q2, p1);
    let d2 = side(q1, q2, p2);
    let d3 = side(p1, p2, q1);
    let d4 = side(p1, p2, q2);
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Project, State, Transition};

    fn machine(states: usize, edges: &[(usize, usize)]) -> Machine {
        let name = |i: usize| format!("S{i}");
        Machine {
            name: "M".into(),
            initial: name(0),
            states: (0..states)
                .map(|i| State {
                    name: name(i),
                    code: Some("chaos.setBehavior(\"stand\")".into()),
                    machine: None,
                    pos: Some([0.0, 0.0]),
                    extra: serde_json::Map::new(),
                })
                .collect(),
            transitions: edges
                .iter()
                .enumerate()
                .map(|(k, &(a, b))| Transition {
                    name: format!("T{k}"),
                    from: name(a),
                    to: name(b),
                    priority: 1,
                    code: "return true".into(),
                    extra: serde_json::Map::new(),
                })
                .collect(),
            extra: serde_json::Map::new(),
        }
    }

    fn positions(m: &Machine) -> HashMap<String, [f64; 2]> {
        layered(m).into_iter().collect()
    }

    #[test]
    fn a_chain_goes_left_to_right_on_one_line() {
        let m = machine(4, &[(0, 1), (1, 2), (2, 3)]);
        let p = positions(&m);
        // Centred on one line (the last node, with no transition, is lower).
        let centre = |i: usize| p[&format!("S{i}")][1] + node_height(usize::from(i < 3)) / 2.0;
        for i in 0..3 {
            let (a, b) = (p[&format!("S{i}")], p[&format!("S{}", i + 1)]);
            assert_eq!(b[0] - a[0], COLUMN_GAP);
            assert!((centre(i) - centre(i + 1)).abs() <= 0.5);
        }
        assert_eq!(p["S0"][0], 0.0, "the initial state in the first column");
    }

    #[test]
    fn columns_are_distances_from_the_initial_state_and_no_two_states_share_a_spot() {
        let text = include_str!("../../../projects/attacker.hfsm.json");
        let project = Project::from_json(text, "attacker.hfsm.json").unwrap();
        for m in &project.machines {
            let p = positions(m);
            assert_eq!(p[&m.initial][0], 0.0, "{}: initial state first", m.name);
            // Columns are distances from the initial state: a transition
            // goes at most one column right.
            for t in &m.transitions {
                assert!(
                    p[&t.to][0] <= p[&t.from][0] + COLUMN_GAP,
                    "{}: {} skips a column",
                    m.name,
                    t.name
                );
            }
            assert!(
                m.transitions.iter().any(|t| p[&t.to][0] > p[&t.from][0]),
                "{}: something flows right",
                m.name
            );
            // No two states on one spot.
            let mut spots: Vec<[i64; 2]> = p.values().map(|q| [q[0] as i64, q[1] as i64]).collect();
            spots.sort_unstable();
            spots.dedup();
            assert_eq!(spots.len(), m.states.len());
        }
    }

    /// A scrambled layered graph: 5 columns of 6, each state wired to two
    /// of the next column in a shuffled order.
    fn scrambled() -> Machine {
        let mut edges = Vec::new();
        let mut x: u64 = 7;
        for c in 0..4 {
            for r in 0..6 {
                for _ in 0..2 {
                    x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
                    let to = (x >> 33) as usize % 6;
                    edges.push((c * 6 + r, (c + 1) * 6 + to));
                }
            }
        }
        // Everything reachable from S0.
        for r in 1..6 {
            edges.push((0, r));
        }
        machine(30, &edges)
    }

    #[test]
    fn the_layout_crosses_far_less_than_a_grid_and_is_the_same_every_time() {
        let m = scrambled();
        let grid: HashMap<String, [f64; 2]> = m
            .states
            .iter()
            .enumerate()
            .map(|(i, s)| {
                (
                    s.name.clone(),
                    [(i % 6) as f64 * 280.0, (i / 6) as f64 * 200.0],
                )
            })
            .collect();
        let laid = positions(&m);
        let (before, after) = (
            crossings(&m, |s| grid.get(s).copied()),
            crossings(&m, |s| laid.get(s).copied()),
        );
        assert!(
            after * 2 < before,
            "crossings: grid {before}, layout {after}"
        );
        assert_eq!(layered(&m), layered(&m), "deterministic");
    }

    #[test]
    fn a_big_machine_is_about_as_wide_as_tall() {
        let p = crate::synthetic::project(&[200]);
        let m = &p.machines[0];
        let laid = positions(m);
        let xs = laid.values().map(|q| q[0]);
        let ys = laid.values().map(|q| q[1]);
        let width = xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min);
        let height = ys.clone().fold(f64::MIN, f64::max) - ys.fold(f64::MAX, f64::min);
        assert!(
            width / height > 0.5 && width / height < 3.0,
            "{width} wide, {height} tall"
        );
        // Still the initial state first, alone on the left.
        assert_eq!(laid[&m.initial][0], 0.0);
        assert_eq!(laid.values().filter(|q| q[0] == 0.0).count(), 1);
    }

    #[test]
    fn long_transitions_and_self_loops_and_empty_machines_are_laid_out() {
        // S0 → S1 → S2 → S3 and back from S3 to S0 (a long one, with
        // waypoints), S2 → S2 (a loop).
        let m = machine(4, &[(0, 1), (1, 2), (2, 3), (3, 0), (2, 2)]);
        let p = positions(&m);
        assert_eq!(p["S3"][0], 3.0 * COLUMN_GAP);
        assert_eq!(p["S0"][0], 0.0);
        // A shortcut S0 → S3 puts S3 next to the start.
        let m = machine(4, &[(0, 1), (1, 2), (2, 3), (0, 3)]);
        assert_eq!(positions(&m)["S3"][0], COLUMN_GAP);
        let empty = machine(0, &[]);
        assert!(layered(&empty).is_empty());
        // An unreachable cycle of two: both placed, one column apart.
        let m = machine(3, &[(1, 2), (2, 1)]);
        let p = positions(&m);
        assert_eq!((p["S2"][0] - p["S1"][0]).abs(), COLUMN_GAP);
    }
}

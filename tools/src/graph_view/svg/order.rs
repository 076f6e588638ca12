//! Which edges of a level are feedback: the ones to draw right to left.
//!
//! The nodes are put in one left-to-right sequence by the greedy heuristic of Eades,
//! Lin and Smyth (1993): sinks go to the right end and sources to the left end while
//! there are any; when only cycles remain, the node that is cheapest to put next goes
//! to the left, which makes its remaining incoming edges feedback. An edge's cost says
//! how wrong it would look running backwards: a signal that an output computes from
//! state alone (a plant's measured position, say) is the natural one to loop back, one
//! computed directly from inputs is not. So loops close through the plant, as a control
//! engineer draws them, rather than wherever a depth-first search happens to meet them.

/// An edge for ordering: from node, to node, cost of drawing it backwards.
pub type Costed = (usize, usize, u32);

/// Whether each edge of `edges` (between `n` nodes) runs against the order found.
pub fn feedback(n: usize, edges: &[Costed]) -> Vec<bool> {
    let mut alive = vec![true; n];
    let mut left: Vec<usize> = Vec::with_capacity(n);
    let mut right: Vec<usize> = Vec::new();
    // Remaining in- and out-degree (self-loops excluded: they never order anything).
    let mut indeg = vec![0usize; n];
    let mut outdeg = vec![0usize; n];
    for &(a, b, _) in edges {
        if a != b {
            outdeg[a] += 1;
            indeg[b] += 1;
        }
    }
    let remove = |v: usize, alive: &mut [bool], indeg: &mut [usize], outdeg: &mut [usize]| {
        alive[v] = false;
        for &(a, b, _) in edges {
            if a == b {
                continue;
            }
            if a == v && alive[b] {
                indeg[b] -= 1;
            }
            if b == v && alive[a] {
                outdeg[a] -= 1;
            }
        }
    };
    let mut left_count = 0;
    while left_count + right.len() < n {
        let mut changed = true;
        while changed {
            changed = false;
            for v in 0..n {
                if alive[v] && outdeg[v] == 0 {
                    remove(v, &mut alive, &mut indeg, &mut outdeg);
                    right.push(v);
                    changed = true;
                } else if alive[v] && indeg[v] == 0 {
                    remove(v, &mut alive, &mut indeg, &mut outdeg);
                    left.push(v);
                    left_count += 1;
                    changed = true;
                }
            }
        }
        // Only cycles remain: the node whose remaining in-edges cost least to reverse
        // (then the one with most outgoing cost, then the first) goes next.
        let cost = |v: usize, incoming: bool| -> u32 {
            edges
                .iter()
                .filter(|&&(a, b, _)| {
                    a != b && alive[a] && alive[b] && if incoming { b == v } else { a == v }
                })
                .map(|&(_, _, c)| c)
                .sum()
        };
        let pick = (0..n)
            .filter(|&v| alive[v])
            .min_by_key(|&v| (cost(v, true), std::cmp::Reverse(cost(v, false)), v));
        if let Some(v) = pick {
            remove(v, &mut alive, &mut indeg, &mut outdeg);
            left.push(v);
            left_count += 1;
        }
    }
    let mut pos = vec![0usize; n];
    for (i, &v) in left.iter().chain(right.iter().rev()).enumerate() {
        pos[v] = i;
    }
    edges
        .iter()
        .map(|&(a, b, _)| a != b && pos[a] >= pos[b])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_has_no_feedback() {
        assert_eq!(feedback(3, &[(0, 1, 10), (1, 2, 10)]), [false, false]);
    }

    #[test]
    fn a_loop_closes_through_its_cheapest_edge() {
        // ref -> controller -> plant -> (cheap: state output) controller.
        let edges = [(0, 1, 10), (1, 2, 10), (2, 1, 1)];
        assert_eq!(feedback(3, &edges), [false, false, true]);
        // The same loop with the costs swapped closes elsewhere.
        let edges = [(0, 1, 10), (1, 2, 1), (2, 1, 10)];
        assert_eq!(feedback(3, &edges), [false, true, false]);
    }

    #[test]
    fn a_plant_feeding_many_loops_closes_all_of_them() {
        // 0 source; 1, 2 controllers; 3 mixer; 4 plant feeding both controllers and
        // a sensor 5 that feeds controller 1.
        let edges = [
            (0, 1, 10),
            (0, 2, 10),
            (1, 3, 10),
            (2, 3, 10),
            (3, 4, 10),
            (4, 1, 1),
            (4, 2, 1),
            (4, 5, 1),
            (5, 1, 10),
        ];
        let fb = feedback(6, &edges);
        assert_eq!(
            fb,
            [false, false, false, false, false, true, true, true, false]
        );
    }
}

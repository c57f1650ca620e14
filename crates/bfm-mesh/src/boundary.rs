//! Boundary curves: the edges with exactly one face, chained into loops.
//!
//! Boundary edges are chained through vertex *fans* (see [`crate::fans`]), not through bare
//! vertices: where two boundary curves touch at a vertex (a bow-tie, or a hole touching the
//! outer rim), each curve continues inside its own fan, so the loops are the true boundary
//! curves of the surface, independent of edge order.
//!
//! A fan of a manifold vertex holds zero or two boundary edges, so on meshes without
//! non-manifold edges every boundary edge lies on exactly one closed loop. Non-manifold edges
//! can leave an odd number of boundary edges in a fan; the curves are then split into open
//! chains (ending at such fans) plus closed loops, each boundary edge used exactly once.

use crate::fans::Fans;
use crate::topology::Edges;

/// Closed boundary loops and open boundary chains.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct BoundaryCurves {
    /// Closed loops: `k` edges as `k` vertices, the first not repeated at the end.
    pub(crate) loops: Vec<Vec<u32>>,
    /// Open chains: `k` edges as `k + 1` vertices (only with non-manifold edges).
    pub(crate) chains: Vec<Vec<u32>>,
}

/// One boundary edge seen as a link between two fans.
#[derive(Debug, Clone, Copy)]
struct Link {
    /// Endpoints in the direction of the edge's face.
    vertices: [u32; 2],
    /// The fan at each endpoint.
    fans: [u32; 2],
}

impl Link {
    /// The endpoint lying in `fan`.
    fn vertex_at(&self, fan: u32) -> u32 {
        if self.fans[0] == fan {
            self.vertices[0]
        } else {
            self.vertices[1]
        }
    }

    /// The far end `(vertex, fan)` when entering the link at `fan`.
    fn other_end(&self, fan: u32) -> (u32, u32) {
        if self.fans[0] == fan {
            (self.vertices[1], self.fans[1])
        } else {
            (self.vertices[0], self.fans[0])
        }
    }
}

/// Traces the boundary curves of `faces`, in time linear in the number of boundary edges
/// plus the number of fans.
///
/// Each curve starts at its lowest-numbered edge, traversed in the direction of that edge's
/// face (so on a consistently oriented surface the loops run with the surface on their left).
pub(crate) fn boundary_curves(faces: &[[u32; 3]], edges: &Edges, fans: &Fans) -> BoundaryCurves {
    let links: Vec<Link> = (0..edges.len())
        .filter(|&e| edges.is_boundary(e))
        .map(|e| {
            let (f, i) = edges.faces_of(e)[0];
            let (j, k) = ((i as usize + 1) % 3, (i as usize + 2) % 3);
            let face = faces[f as usize];
            Link {
                vertices: [face[j], face[k]],
                fans: [fans.of_corner(f, j), fans.of_corner(f, k)],
            }
        })
        .collect();
    if links.is_empty() {
        return BoundaryCurves::default();
    }
    // CSR adjacency: the links at each fan.
    let mut offsets = vec![0u32; fans.len() + 1];
    for link in &links {
        for fan in link.fans {
            offsets[fan as usize + 1] += 1;
        }
    }
    for k in 0..fans.len() {
        offsets[k + 1] += offsets[k];
    }
    let mut fill = offsets.clone();
    let mut at_fan = vec![0u32; links.len() * 2];
    for (l, link) in links.iter().enumerate() {
        for fan in link.fans {
            at_fan[fill[fan as usize] as usize] = l as u32;
            fill[fan as usize] += 1;
        }
    }
    let mut tracer = Tracer {
        links: &links,
        offsets: &offsets,
        at_fan: &at_fan,
        used: vec![false; links.len()],
        // Per fan, the position in `at_fan` before which all its links are used.
        cursor: offsets[..fans.len()].to_vec(),
    };
    let mut curves = BoundaryCurves::default();
    // Open chains first, from fans with an odd number of links, so that every walk started
    // afterwards closes up.
    for fan in 0..fans.len() as u32 {
        if !tracer.remaining_is_even(fan) {
            if let Some(l) = tracer.next_unused(fan) {
                let start = (links[l as usize].vertex_at(fan), fan);
                curves.chains.push(tracer.walk(l, start, false));
            }
        }
    }
    for l in 0..links.len() as u32 {
        if !tracer.used[l as usize] {
            let link = links[l as usize];
            let start = (link.vertices[0], link.fans[0]);
            curves.loops.push(tracer.walk(l, start, true));
        }
    }
    curves
}

/// Walk state over the fan graph.
struct Tracer<'a> {
    links: &'a [Link],
    offsets: &'a [u32],
    at_fan: &'a [u32],
    used: Vec<bool>,
    cursor: Vec<u32>,
}

impl Tracer<'_> {
    /// An unused link at `fan`, if any (amortized O(1): used links are skipped for good).
    fn next_unused(&mut self, fan: u32) -> Option<u32> {
        let end = self.offsets[fan as usize + 1];
        let cursor = &mut self.cursor[fan as usize];
        while *cursor < end {
            let l = self.at_fan[*cursor as usize];
            if !self.used[l as usize] {
                return Some(l);
            }
            *cursor += 1;
        }
        None
    }

    /// Whether an even number of `fan`'s links are still unused.
    fn remaining_is_even(&self, fan: u32) -> bool {
        let range = self.offsets[fan as usize] as usize..self.offsets[fan as usize + 1] as usize;
        self.at_fan[range]
            .iter()
            .filter(|&&l| !self.used[l as usize])
            .count()
            % 2
            == 0
    }

    /// Walks from `start` along `first` and then any unused link, until stuck or (when
    /// `closed`) back at the start fan. Returns the visited vertices; a closed walk does not
    /// repeat its start vertex.
    fn walk(&mut self, first: u32, start: (u32, u32), closed: bool) -> Vec<u32> {
        let mut vertices = vec![start.0];
        let mut link = first;
        let mut fan = start.1;
        loop {
            self.used[link as usize] = true;
            let (v, next_fan) = self.links[link as usize].other_end(fan);
            fan = next_fan;
            if closed && fan == start.1 {
                return vertices;
            }
            vertices.push(v);
            match self.next_unused(fan) {
                Some(next) => link = next,
                None => return vertices,
            }
        }
    }
}

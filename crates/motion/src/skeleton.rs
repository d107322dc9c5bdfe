//! Queries on a [`Skeleton`]: names, parents, children, chains, rest pose and a robust scale.

use super::Skeleton;
use glam::Vec3;

impl Skeleton {
    pub fn len(&self) -> usize {
        self.joints.len()
    }

    pub fn is_empty(&self) -> bool {
        self.joints.is_empty()
    }

    /// Index of the joint with exactly this name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|joint| joint.name == name)
    }

    pub fn parent(&self, joint: usize) -> Option<usize> {
        self.joints[joint].parent
    }

    /// Children of every joint, in skeleton order.
    pub fn children(&self) -> Vec<Vec<usize>> {
        let mut children = vec![Vec::new(); self.len()];
        for (index, joint) in self.joints.iter().enumerate() {
            if let Some(parent) = joint.parent {
                children[parent].push(index);
            }
        }
        children
    }

    /// Joints from the root down to `joint`, both included.
    pub fn chain(&self, joint: usize) -> Vec<usize> {
        let mut chain = vec![joint];
        while let Some(parent) = self.joints[*chain.last().unwrap()].parent {
            chain.push(parent);
        }
        chain.reverse();
        chain
    }

    /// Number of ancestors (0 for the root).
    pub fn depth(&self, joint: usize) -> usize {
        self.chain(joint).len() - 1
    }

    /// World joint positions in the rest pose (OFFSETs added down the tree, no rotation).
    pub fn rest_positions(&self) -> Vec<Vec3> {
        let mut positions: Vec<Vec3> = Vec::with_capacity(self.len());
        for joint in &self.joints {
            let base = joint.parent.map_or(Vec3::ZERO, |parent| positions[parent]);
            positions.push(base + joint.offset);
        }
        positions
    }

    /// Rest-pose points: every joint, then every end site.
    fn rest_points(&self) -> Vec<Vec3> {
        let rest = self.rest_positions();
        let ends: Vec<Vec3> =
            self.joints.iter().zip(&rest).filter_map(|(joint, at)| joint.end_site.map(|end| *at + end)).collect();
        [rest, ends].concat()
    }

    fn rest_extent(&self, axis: usize) -> f32 {
        extent(&self.rest_points())[axis]
    }

    /// The axis the rest pose stands along, by `up_axis_of` its extent.
    pub fn up_axis(&self) -> usize {
        up_axis_of(extent(&self.rest_points()))
    }

    /// A robust size of the character, used to scale thresholds and tolerances: the rest pose's
    /// extent along [`Skeleton::up_axis`], end sites included. When that is small next to the
    /// skeleton's bone-length span (the longest path through the tree, e.g. hand to foot), the
    /// span is used instead; a skeleton with no extent at all gets 1.
    pub fn height(&self) -> f32 {
        if self.rest_pose_stands() {
            self.rest_extent(self.up_axis())
        } else {
            let span = self.bone_span();
            if span > 0.0 { span } else { 1.0 }
        }
    }

    /// Whether the rest pose looks like a standing character: its extent along the up axis is at
    /// least a quarter of the bone span. Rokoko, for one, writes every OFFSET along +X.
    pub fn rest_pose_stands(&self) -> bool {
        let vertical = self.rest_extent(self.up_axis());
        vertical > 0.0 && vertical >= 0.25 * self.bone_span()
    }

    /// Longest path between two joints or end sites, summing bone lengths.
    fn bone_span(&self) -> f32 {
        // Longest downward path from each joint, filled leaves first (children follow parents).
        let mut down = vec![0.0f32; self.len()];
        let mut best = 0.0f32;
        let children = self.children();
        for index in (0..self.len()).rev() {
            let joint = &self.joints[index];
            let mut branches: Vec<f32> = children[index].iter().map(|&c| down[c] + self.joints[c].offset.length()).collect();
            branches.extend(joint.end_site.map(|end| end.length()));
            branches.sort_by(|a, b| b.total_cmp(a));
            down[index] = branches.first().copied().unwrap_or(0.0);
            best = best.max(branches.iter().take(2).sum());
        }
        best
    }
}

/// How far `points` spread along each world axis (zero for no points).
pub(crate) fn extent(points: &[Vec3]) -> Vec3 {
    let (low, high) = points.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    (high - low).max(Vec3::ZERO)
}

/// The axis a figure that spreads `extent` far along each world axis stands along: Y (1) as BVH
/// intends, or Z (2) for the many rigs exported Z-up (Blender, MakeHuman) and turned upright by
/// the root's rotation; whichever of the two it extends further along.
pub(crate) fn up_axis_of(extent: Vec3) -> usize {
    if extent.z > extent.y { 2 } else { 1 }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use motif_bvh::{Channel, Joint};

    pub(crate) fn joint(name: &str, parent: Option<usize>, offset: [f32; 3], channels: &[Channel]) -> Joint {
        Joint {
            name: name.to_string(),
            parent,
            offset: Vec3::from(offset),
            channels: channels.to_vec(),
            first_channel: 0,
            end_site: None,
        }
    }

    /// Fills `first_channel` from the channel counts, as a reader would.
    pub(crate) fn skeleton(mut joints: Vec<Joint>) -> Skeleton {
        let mut next = 0;
        for joint in &mut joints {
            joint.first_channel = next;
            next += joint.channels.len();
        }
        Skeleton { joints }
    }

    #[test]
    fn queries() {
        let mut joints = vec![
            joint("root", None, [0.0, 1.0, 0.0], &[]),
            joint("a", Some(0), [0.0, -0.5, 0.0], &[]),
            joint("b", Some(1), [0.0, -0.5, 0.0], &[]),
            joint("c", Some(0), [0.0, 0.6, 0.0], &[]),
        ];
        joints[3].end_site = Some(Vec3::new(0.0, 0.1, 0.0));
        let s = skeleton(joints);
        assert_eq!(s.find("b"), Some(2));
        assert_eq!(s.find("B"), None);
        assert_eq!(s.children(), vec![vec![1, 3], vec![2], vec![], vec![]]);
        assert_eq!(s.chain(2), vec![0, 1, 2]);
        assert_eq!(s.depth(2), 2);
        assert_eq!(s.rest_positions()[2], Vec3::ZERO);
        // From b (y = 0) to c's end site (y = 1.7).
        assert!((s.height() - 1.7).abs() < 1e-6);
    }

    #[test]
    fn height_of_z_up_and_lying_rigs() {
        let z_up = skeleton(vec![
            joint("root", None, [0.0, 0.0, 0.0], &[]),
            joint("leg", Some(0), [0.0, 0.0, -1.0], &[]),
            joint("head", Some(0), [0.0, 0.05, 0.8], &[]),
        ]);
        assert_eq!(z_up.up_axis(), 2);
        assert!((z_up.height() - 1.8).abs() < 1e-6);
        let lying = skeleton(vec![
            joint("root", None, [0.0, 0.0, 0.0], &[]),
            joint("leg", Some(0), [-1.0, 0.0, 0.0], &[]),
            joint("head", Some(0), [0.8, 0.05, 0.0], &[]),
        ]);
        assert_eq!(lying.up_axis(), 1);
        assert!((lying.height() - (1.0 + 0.8f32.hypot(0.05))).abs() < 1e-6);
        let point = skeleton(vec![joint("root", None, [0.0; 3], &[])]);
        assert_eq!(point.height(), 1.0);
    }
}

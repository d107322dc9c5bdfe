//! Animated glTF 2.0 binary (.glb), the document built from `gltf-json`'s types.
//!
//! Each joint is a node named as in the BVH, under its parent, with its OFFSET (in metres) as rest
//! translation, and each End Site a leaf node `<joint>_end` under its joint; a skin lists them all
//! so importers (Blender) build an armature whose last bones have their length. One animation samples
//! every joint's rotation, and the translation of joints with position channels, at each frame's
//! time. The conversion to +Y up sits in the root joints' rotations and translations only: every
//! other local transform is the BVH's, scaled.

use crate::{Conversion, Point, points};
use glam::{Mat4, Quat, Vec3};
use gltf_json as json;
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::animation::{Interpolation, Property};
use json::validation::Checked::Valid;
use json::validation::USize64;
use motif_motion::Motion;
use std::borrow::Cow;

/// `motion` as a .glb file's bytes; `Err` only where the file would pass glTF's 4 GiB limit.
pub fn glb(motion: &Motion, conversion: Conversion) -> Result<Vec<u8>, String> {
    let skeleton = &motion.skeleton;
    let (n, frames) = (skeleton.len(), motion.frames());
    let mut doc = Document::new();

    let rest = |j: usize| local(motion, conversion, j, skeleton.joints[j].offset, Quat::IDENTITY);
    // Node k is point k: the joints, then the End Sites, each a leaf under its joint at its OFFSET.
    let points = points(skeleton);
    let nodes: Vec<json::Index<json::Node>> = (0..points.len()).map(|k| json::Index::new(k as u32)).collect();
    let mut children: Vec<Vec<json::Index<json::Node>>> =
        skeleton.children().iter().map(|c| c.iter().map(|&c| nodes[c]).collect()).collect();
    let mut transforms = Vec::with_capacity(points.len());
    for (k, &point) in points.iter().enumerate() {
        transforms.push(match point {
            Point::Joint(j) => rest(j),
            Point::EndSite(j) => {
                children[j].push(nodes[k]);
                (skeleton.joints[j].end_site.unwrap_or_default() * conversion.unit.metres(), Quat::IDENTITY)
            }
        });
    }
    for (&point, &(translation, rotation)) in points.iter().zip(&transforms) {
        let children = match point {
            Point::Joint(j) => std::mem::take(&mut children[j]),
            Point::EndSite(_) => Vec::new(),
        };
        doc.root.push(json::Node {
            name: Some(point.name(skeleton)),
            translation: Some(translation.to_array()),
            rotation: (rotation != Quat::IDENTITY).then(|| json::scene::UnitQuaternion(rotation.to_array())),
            children: (!children.is_empty()).then_some(children),
            ..Default::default()
        });
    }
    let roots = (0..n).filter(|&j| skeleton.parent(j).is_none()).map(|j| nodes[j]).collect();
    doc.root.push(json::Scene { extensions: None, extras: Default::default(), name: None, nodes: roots });
    doc.root.scene = Some(json::Index::new(0));

    if n > 0 {
        // Every point is a joint of the skin, End Sites too: an importer (Blender) then gives each
        // chain's last bone its length.
        let mut world = Vec::with_capacity(points.len());
        for (&point, &(t, r)) in points.iter().zip(&transforms) {
            let parent = match point {
                Point::Joint(j) => skeleton.parent(j).map_or(Mat4::IDENTITY, |p| world[p]),
                Point::EndSite(j) => world[j],
            };
            world.push(parent * Mat4::from_rotation_translation(r, t));
        }
        let inverse: Vec<f32> = world.iter().flat_map(|m| m.inverse().to_cols_array()).collect();
        let inverse_bind_matrices = Some(doc.accessor(&inverse, Type::Mat4));
        doc.root.push(json::Skin {
            extensions: None,
            extras: Default::default(),
            inverse_bind_matrices,
            joints: nodes.clone(),
            name: Some("skeleton".into()),
            skeleton: nodes.first().copied(),
        });
    }

    if n > 0 && frames > 0 {
        let times: Vec<f32> = (0..frames).map(|f| (f as f64 * motion.frame_time) as f32).collect();
        let input = doc.accessor(&times, Type::Scalar);
        let mut animation = json::Animation {
            extensions: None,
            extras: Default::default(),
            channels: Vec::new(),
            name: Some("motion".into()),
            samplers: Vec::new(),
        };
        for (j, joint) in skeleton.joints.iter().enumerate() {
            let mut rotations = Vec::with_capacity(frames * 4);
            let mut translations = Vec::with_capacity(frames * 3);
            let mut previous = Quat::IDENTITY;
            for f in 0..frames {
                let at = f * n + j;
                let (t, mut q) = local(motion, conversion, j, motion.translations[at], motion.rotations[at]);
                // q and −q are one rotation; the sign nearer the last frame's keeps slerp short.
                if q.dot(previous) < 0.0 {
                    q = -q;
                }
                previous = q;
                rotations.extend(q.to_array());
                translations.extend(t.to_array());
            }
            let output = doc.accessor(&rotations, Type::Vec4);
            channel(&mut animation, nodes[j], Property::Rotation, input, output);
            if joint.channels.iter().any(|c| !c.is_rotation()) {
                let output = doc.accessor(&translations, Type::Vec3);
                channel(&mut animation, nodes[j], Property::Translation, input, output);
            }
        }
        doc.root.push(animation);
    }
    doc.finish()
}

/// Joint `j`'s local translation and rotation in glTF's space: the root's turned to +Y up, every
/// translation scaled to metres.
fn local(motion: &Motion, conversion: Conversion, j: usize, translation: Vec3, rotation: Quat) -> (Vec3, Quat) {
    if motion.skeleton.parent(j).is_some() {
        (translation * conversion.unit.metres(), rotation)
    } else {
        (conversion.point(translation), (conversion.rotation() * rotation).normalize())
    }
}

type Accessor = json::Index<json::Accessor>;

/// A linear sampler from `input` (times) to `output` (values), driving `path` of `node`.
fn channel(animation: &mut json::Animation, node: json::Index<json::Node>, path: Property, input: Accessor, output: Accessor) {
    let sampler = json::Index::push(
        &mut animation.samplers,
        json::animation::Sampler {
            extensions: None,
            extras: Default::default(),
            input,
            interpolation: Valid(Interpolation::Linear),
            output,
        },
    );
    animation.channels.push(json::animation::Channel {
        sampler,
        target: json::animation::Target { extensions: None, extras: Default::default(), node, path: Valid(path) },
        extensions: None,
        extras: Default::default(),
    });
}

/// The glTF document and the one binary buffer its accessors view.
struct Document {
    root: json::Root,
    bin: Vec<u8>,
}

impl Document {
    fn new() -> Document {
        let mut root =
            json::Root { asset: json::Asset { generator: Some("Motif".into()), ..Default::default() }, ..Default::default() };
        root.push(json::Buffer { byte_length: USize64(0), name: None, uri: None, extensions: None, extras: Default::default() });
        Document { root, bin: Vec::new() }
    }

    /// `values` appended to the buffer (all f32, so every view stays 4-byte aligned) behind a view
    /// and an accessor of `kind`. Scalars carry min and max, as animation inputs must.
    fn accessor(&mut self, values: &[f32], kind: Type) -> Accessor {
        let offset = self.bin.len();
        self.bin.extend(values.iter().flat_map(|v| v.to_le_bytes()));
        let view = self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(values.len() * 4),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: None,
            extensions: None,
            extras: Default::default(),
        });
        let bound = |pick: fn(f32, f32) -> f32| values.iter().copied().reduce(pick).map(|v| json::Value::from(vec![v]));
        let scalar = kind == Type::Scalar;
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(values.len() / kind.multiplicity()),
            component_type: Valid(GenericComponentType(ComponentType::F32)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(kind),
            min: if scalar { bound(f32::min) } else { None },
            max: if scalar { bound(f32::max) } else { None },
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn finish(mut self) -> Result<Vec<u8>, String> {
        self.root.buffers[0].byte_length = USize64::from(self.bin.len());
        let json = json::serialize::to_vec(&self.root).map_err(|e| format!("glTF document: {e}"))?;
        // Header, two chunk headers, and each chunk padded to 4 bytes.
        let length = 12 + 8 + json.len().next_multiple_of(4) + 8 + self.bin.len().next_multiple_of(4);
        let length = u32::try_from(length).map_err(|_| format!("{length} bytes is past the .glb limit of 4 GiB"))?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header { magic: *b"glTF", version: 2, length },
            json: Cow::Owned(json),
            bin: Some(Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(|e| format!("glTF binary: {e}"))
    }
}

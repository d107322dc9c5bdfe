use super::*;
use glam::{Mat4, Quat, Vec3};
use motif_bvh::{self as bvh, Channel::*, Joint};
use motif_motion::Skeleton;

fn joint(name: &str, parent: Option<usize>, offset: [f32; 3], channels: &[bvh::Channel], first: usize) -> Joint {
    let (channels, first_channel) = (channels.to_vec(), first);
    Joint { name: name.into(), parent, offset: Vec3::from(offset), channels, first_channel, end_site: None }
}

/// A figure 170 units tall standing along Z (hips at 100), walking along X, bending its knees; the
/// feet and the head end in End Sites.
fn z_up_walk(frames: usize) -> Motion {
    let mut skeleton = Skeleton {
        joints: vec![
            joint("Hips", None, [0.0, 0.0, 100.0], &[Xposition, Yposition, Zposition, Zrotation, Xrotation, Yrotation], 0),
            joint("Knee", Some(0), [10.0, 0.0, -50.0], &[Zrotation, Xrotation, Yrotation], 6),
            joint("Foot", Some(1), [0.0, 0.0, -50.0], &[Zrotation, Xrotation, Yrotation], 9),
            joint("Head", Some(0), [0.0, 5.0, 70.0], &[Zrotation, Xrotation, Yrotation], 12),
            joint("Knee2", Some(0), [-10.0, 0.0, -50.0], &[Zrotation, Xrotation, Yrotation], 15),
            joint("Foot2", Some(4), [0.0, 0.0, -50.0], &[Zrotation, Xrotation, Yrotation], 18),
        ],
    };
    for (j, end) in [(2, [5.0, 0.0, 0.0]), (3, [0.0, 0.0, 10.0]), (5, [5.0, 0.0, 0.0])] {
        skeleton.joints[j].end_site = Some(Vec3::from(end));
    }
    let mut rotations = Vec::new();
    let mut translations = Vec::new();
    for f in 0..frames {
        let t = f as f32 / 10.0;
        let bend = Quat::from_rotation_x(0.5 * t.sin());
        rotations.extend([
            Quat::from_rotation_z(t),
            bend,
            Quat::IDENTITY,
            Quat::from_rotation_y(0.2),
            bend.inverse(),
            Quat::IDENTITY,
        ]);
        translations.extend(skeleton.joints.iter().map(|j| j.offset));
        translations[f * 6] = Vec3::new(30.0 * t, 0.0, 100.0);
    }
    Motion { skeleton, frame_time: 0.1, rotations, translations }
}

/// World joint positions at every frame, by the nodes and animation of a .glb: `(names, positions)`.
fn decode_glb(bytes: &[u8]) -> (Vec<String>, Vec<Vec3>) {
    let gltf = gltf::Gltf::from_slice(bytes).expect("a valid glb");
    let blob = gltf.blob.clone().expect("a binary chunk");
    let nodes: Vec<gltf::Node> = gltf.nodes().collect();
    let mut parent = vec![None; nodes.len()];
    for node in &nodes {
        for child in node.children() {
            parent[child.index()] = Some(node.index());
        }
    }
    let rest: Vec<(Vec3, Quat)> = nodes
        .iter()
        .map(|n| {
            let (t, r, _) = n.transform().decomposed();
            (Vec3::from(t), Quat::from_array(r))
        })
        .collect();
    let animation = gltf.animations().next().expect("one animation");
    let mut rotations: Vec<Option<Vec<Quat>>> = vec![None; nodes.len()];
    let mut translations: Vec<Option<Vec<Vec3>>> = vec![None; nodes.len()];
    let mut frames = 0;
    for channel in animation.channels() {
        let reader = channel.reader(|_| Some(&blob));
        let node = channel.target().node().index();
        frames = reader.read_inputs().unwrap().count();
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Rotations(r) => {
                rotations[node] = Some(r.into_f32().map(Quat::from_array).collect())
            }
            gltf::animation::util::ReadOutputs::Translations(t) => translations[node] = Some(t.map(Vec3::from).collect()),
            _ => panic!("only rotations and translations"),
        }
    }
    let mut positions = Vec::new();
    for f in 0..frames {
        let mut world = vec![Mat4::IDENTITY; nodes.len()];
        // Parents come first: the nodes are the joints in skeleton order.
        for j in 0..nodes.len() {
            let t = translations[j].as_ref().map_or(rest[j].0, |t| t[f]);
            let r = rotations[j].as_ref().map_or(rest[j].1, |r| r[f]);
            world[j] = parent[j].map_or(Mat4::IDENTITY, |p| world[p]) * Mat4::from_rotation_translation(r, t);
            positions.push(world[j].w_axis.truncate());
        }
    }
    (nodes.iter().map(|n| n.name().unwrap_or_default().to_string()).collect(), positions)
}

fn max_distance(a: &[Vec3], b: &[Vec3]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(p, q)| p.distance(*q)).fold(0.0, f32::max)
}

#[test]
fn units_are_guessed_from_height() {
    assert_eq!(Unit::guess(1.7), Unit::Metres);
    assert_eq!(Unit::guess(17.0), Unit::Decimetres);
    assert_eq!(Unit::guess(180.0), Unit::Centimetres);
    assert_eq!(Unit::guess(1650.0), Unit::Millimetres);
    assert_eq!(Unit::guess(68.0), Unit::Inches);
    assert!(Unit::ALL.iter().all(|&u| Unit::parse(u.name()) == Some(u)));
}

#[test]
fn a_z_up_clip_stands_up_in_metres() {
    let motion = z_up_walk(20);
    let conversion = Conversion::of(&motion);
    assert_eq!(conversion, Conversion { unit: Unit::Centimetres, up_axis: 2 });
    let positions = conversion.world_positions(&motion);
    // Hips 1 m up (+Y), the head above them, the walk along +X.
    assert!((positions[0] - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6);
    assert!(positions[3].y > 1.6);
    assert!((positions[19 * 6].x - 0.3 * 1.9).abs() < 1e-5);

    // The head's End Site: 10 cm up its bone, which turns 0.2 rad about the clip's Y (glTF's −Z).
    let points = conversion.world_points(&motion);
    assert_eq!(points.len(), 20 * 9);
    let head_end = positions[3] + 0.1 * Vec3::new(0.2f32.sin(), 0.2f32.cos(), 0.0);
    assert!((points[7] - head_end).length() < 1e-6, "{} vs {head_end}", points[7]);

    let bytes = glb(&motion, conversion).unwrap();
    let (names, decoded) = decode_glb(&bytes);
    assert_eq!(names, ["Hips", "Knee", "Foot", "Head", "Knee2", "Foot2", "Foot_end", "Head_end", "Foot2_end"]);
    assert!(max_distance(&decoded, &points) < 1e-6);
}

#[test]
fn the_document_is_valid_gltf() {
    let motion = z_up_walk(5);
    let bytes = glb(&motion, Conversion::of(&motion)).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    assert_eq!(u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, bytes.len());
    let gltf = gltf::Gltf::from_slice(&bytes).unwrap();
    let animation = gltf.animations().next().unwrap();
    // A rotation per joint, a translation for the one joint with position channels; End Sites stay.
    assert_eq!(animation.channels().count(), 7);
    assert_eq!(gltf.skins().next().unwrap().joints().count(), 9);
    let head = gltf.nodes().nth(3).unwrap();
    let end = head.children().next().expect("the head's End Site under it");
    assert_eq!(end.name(), Some("Head_end"));
    assert!(Vec3::from(end.transform().decomposed().0).distance(Vec3::new(0.0, 0.0, 0.1)) < 1e-7);
    let times = animation.samplers().next().unwrap().input();
    assert_eq!((times.count(), times.min(), times.max()), (5, Some(vec![0.0].into()), Some(vec![0.4f32].into())));
}

#[test]
fn csv_lists_every_joint_at_every_frame() {
    let mut motion = z_up_walk(3);
    motion.skeleton.joints[3].name = "Head,top".into();
    let conversion = Conversion::of(&motion);
    let text = csv(&motion, conversion);
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("frame,time,Hips_x,Hips_y,Hips_z,Knee_x,"));
    assert!(lines[0].contains(",\"Head,top_x\",\"Head,top_y\",\"Head,top_z\",Knee2_x,"));
    assert!(lines[0].ends_with(",Foot2_z,Foot_end_x,Foot_end_y,Foot_end_z,\"Head,top_end_x\",\"Head,top_end_y\",\"Head,top_end_z\",Foot2_end_x,Foot2_end_y,Foot2_end_z"));
    let row: Vec<f32> = lines[3].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(row.len(), 2 + 3 * 9);
    assert_eq!(&row[..2], &[2.0, 0.2]);
    let positions = conversion.world_points(&motion);
    for (j, p) in positions[18..27].iter().enumerate() {
        assert!((Vec3::new(row[2 + 3 * j], row[3 + 3 * j], row[4 + 3 * j]) - *p).length() < 1e-5);
    }
}

#[test]
fn every_shared_clip_round_trips_through_glb() {
    for (name, text) in motif_testdata::all() {
        let motion = Motion::from_bvh(&bvh::read(&text).unwrap());
        let conversion = Conversion::of(&motion);
        let bytes = glb(&motion, conversion).unwrap();
        let (names, decoded) = decode_glb(&bytes);
        let ends = text.matches("End Site").count();
        assert_eq!(names.len(), motion.skeleton.len() + ends, "{name}: a node per joint and per End Site");
        let height = motion.skeleton.height() * conversion.unit.metres();
        let error = max_distance(&decoded, &conversion.world_points(&motion)) / height;
        println!(
            "{name}: height {:.1} → unit {}, up axis {}, {} frames, {:.0} kB .glb, decoded vs FK {error:.1e} × height",
            motion.skeleton.height(),
            conversion.unit.name(),
            conversion.up_axis,
            motion.frames(),
            bytes.len() as f64 / 1e3
        );
        assert!(error < 1e-5, "{name}: {error}");
    }
}

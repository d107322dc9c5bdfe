use super::Bvh;

pub fn write(_bvh: &Bvh) -> String {
    unimplemented!("bvh writer: being written")
}

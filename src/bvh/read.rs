use super::{Bvh, ParseError};

pub fn read(_text: &str) -> Result<Bvh, ParseError> {
    unimplemented!("bvh reader: being written")
}

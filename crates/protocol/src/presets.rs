//! The training presets as the page offers them: `Train` names one, and the engine reads the name
//! with `motif_gan::Preset::parse` (a test of the `motif` package holds both lists equal). The page
//! cannot name the GAN crate, so the menu lives here.

/// Every preset's name, in the menu's order.
pub const NAMES: [&str; 4] = ["fast", "balanced", "quality", "tiny"];

/// What the preset menu says, or `None` for a name that is not a preset. `tiny` lets the browser
/// tests (and a curious class) run the whole pipeline in seconds; it is not meant to look good.
pub fn label(name: &str) -> Option<&'static str> {
    Some(match name {
        "fast" => "fast",
        "balanced" => "balanced",
        "quality" => "quality (2× slower: closer to the clip, less variety)",
        "tiny" => "tiny test (seconds, rough)",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_has_a_label_and_nothing_else_does() {
        assert!(NAMES.iter().all(|name| label(name).is_some()));
        assert_eq!(label("fastest"), None);
    }
}

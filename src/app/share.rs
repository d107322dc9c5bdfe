//! Share links: the page URL carries the clip source and the settings that reproduce a result.

use super::dom;

/// What a link asks for; every field is optional except where the clip comes from.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Link {
    /// A demo clip's name (`demo`, `quadruped`, `hexapod`) or a URL.
    pub clip: Option<String>,
    pub frames: Option<usize>,
    pub seed: Option<u64>,
    pub preset: Option<String>,
    pub structure: Option<usize>,
}

impl Link {
    /// The link the page was opened with.
    pub fn from_page() -> Link {
        let number = |name| dom::query_param(name).and_then(|v| v.trim().parse::<u64>().ok());
        Link {
            clip: dom::query_param("clip").filter(|c| !c.trim().is_empty()),
            frames: number("frames").map(|v| v as usize),
            seed: number("seed"),
            preset: dom::query_param("preset"),
            structure: number("structure").map(|v| v as usize),
        }
    }

    /// Whether the link names a result to reproduce (not just a clip to show).
    pub fn wants_result(&self) -> bool {
        self.frames.is_some()
    }

    /// The absolute URL of this page with these parameters.
    pub fn url(&self) -> String {
        let Ok(params) = web_sys::UrlSearchParams::new() else { return String::new() };
        if let Some(clip) = &self.clip {
            params.append("clip", clip);
        }
        let numbers =
            [("frames", self.frames.map(|v| v as u64)), ("seed", self.seed), ("structure", self.structure.map(|v| v as u64))];
        for (name, value) in numbers {
            if let Some(value) = value {
                params.append(name, &value.to_string());
            }
        }
        if let Some(preset) = &self.preset {
            params.append("preset", preset);
        }
        let location = dom::window().location();
        let base = format!("{}{}", location.origin().unwrap_or_default(), location.pathname().unwrap_or_default());
        format!("{base}?{}", String::from(params.to_string()))
    }
}

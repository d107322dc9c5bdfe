//! The live loss plot: reconstruction and critic losses per level, log scale, on a small canvas.

use super::dom;
use motif_protocol::Point;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

pub fn draw(canvas: &HtmlCanvasElement, points: &[Point], levels: usize) {
    let ratio = dom::window().device_pixel_ratio();
    let (w, h) = ((canvas.client_width().max(1) as f64 * ratio) as u32, (canvas.client_height().max(1) as f64 * ratio) as u32);
    if canvas.width() != w || canvas.height() != h {
        canvas.set_width(w);
        canvas.set_height(h);
    }
    let Ok(Some(context)) = canvas.get_context_with_context_options("2d", &dom::software_canvas()) else { return };
    let c: CanvasRenderingContext2d = context.unchecked_into();
    let dark = dom::prefers_dark();
    let (w, h) = (w as f64, h as f64);
    c.clear_rect(0.0, 0.0, w, h);
    if points.is_empty() {
        return;
    }
    let values = points.iter().flat_map(|p| [p.reconstruction, p.critic.abs()]).filter(|v| *v > 0.0 && v.is_finite());
    let (lo, hi) = values.fold((f32::MAX, f32::MIN), |(lo, hi), v| (lo.min(v.log10()), hi.max(v.log10())));
    if lo > hi {
        return;
    }
    let (lo, hi) = (lo.floor() as f64, (hi.ceil() as f64).max(lo.floor() as f64 + 1.0));
    let pad = 4.0 * ratio;
    let x = |i: usize| pad + (w - 2.0 * pad) * i as f64 / (points.len().max(2) - 1) as f64;
    let y = |v: f32| {
        let v = (v.abs().max(1e-12) as f64).log10();
        pad + (h - 2.0 * pad) * (1.0 - (v - lo) / (hi - lo))
    };

    // Level boundaries and labels.
    c.set_font(&format!("{}px system-ui, sans-serif", (10.0 * ratio).round()));
    c.set_fill_style_str(if dark { "#9aa3b2" } else { "#5d6677" });
    c.set_stroke_style_str(if dark { "rgba(190,200,220,0.2)" } else { "rgba(60,70,90,0.2)" });
    c.set_line_width(ratio);
    c.begin_path();
    for (i, p) in points.iter().enumerate() {
        if i == 0 || points[i - 1].level != p.level {
            c.move_to(x(i), 0.0);
            c.line_to(x(i), h);
            let _ = c.fill_text(&format!("L{}/{levels}", p.level + 1), x(i) + 2.0 * ratio, h - 3.0 * ratio);
        }
    }
    c.stroke();
    let _ = c.fill_text(&format!("1e{hi}"), w - 30.0 * ratio, 11.0 * ratio);
    let _ = c.fill_text(&format!("1e{lo}"), w - 30.0 * ratio, h - 14.0 * ratio);

    type Series = (&'static str, fn(&Point) -> f32);
    let series: [Series; 2] = [
        (if dark { "#6b9cff" } else { "#2f6fde" }, |p| p.reconstruction),
        (if dark { "#fb923c" } else { "#c2410c" }, |p| p.critic),
    ];
    c.set_line_width(1.5 * ratio);
    for (color, value) in series {
        c.set_stroke_style_str(color);
        c.begin_path();
        for (i, p) in points.iter().enumerate() {
            // Each level starts its own line.
            if i == 0 || points[i - 1].level != p.level { c.move_to(x(i), y(value(p))) } else { c.line_to(x(i), y(value(p))) }
        }
        c.stroke();
    }
}

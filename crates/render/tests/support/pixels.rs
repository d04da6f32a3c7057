//! Pixel look-ups in tightly packed RGBA8 frames of the offscreen renders, shared by the native
//! golden-image tests and the browser tests.
#![allow(dead_code)]

use glam::Vec2;
use rm501_render::palette;

/// The size of every test render (width a multiple of 64).
pub const RENDER_PX: (u32, u32) = (256, 192);

/// The RGB of pixel (x, y), `None` outside the frame.
pub fn pixel(rgba: &[u8], x: i64, y: i64) -> Option<[u8; 3]> {
    pixel_in(rgba, RENDER_PX, x, y)
}

/// [`pixel`] in a frame of `size_px`.
pub fn pixel_in(rgba: &[u8], size_px: (u32, u32), x: i64, y: i64) -> Option<[u8; 3]> {
    let (w, h) = (i64::from(size_px.0), i64::from(size_px.1));
    ((0..w).contains(&x) && (0..h).contains(&y)).then(|| {
        let i = ((y * w + x) * 4) as usize;
        [rgba[i], rgba[i + 1], rgba[i + 2]]
    })
}

/// Pixels within `radius_px` (a square) of `centre`.
pub fn window(rgba: &[u8], centre: Vec2, radius_px: i64) -> Vec<[u8; 3]> {
    window_in(rgba, RENDER_PX, centre, radius_px)
}

/// [`window`] in a frame of `size_px`.
pub fn window_in(rgba: &[u8], size_px: (u32, u32), centre: Vec2, radius_px: i64) -> Vec<[u8; 3]> {
    let (cx, cy) = (centre.x.round() as i64, centre.y.round() as i64);
    (cy - radius_px..=cy + radius_px)
        .flat_map(|y| (cx - radius_px..=cx + radius_px).map(move |x| (x, y)))
        .filter_map(|(x, y)| pixel_in(rgba, size_px, x, y))
        .collect()
}

/// The clear colour as RGB8.
pub fn background_rgb() -> [u8; 3] {
    palette::BACKGROUND.map(|c| (c * 255.0).round() as u8)
}

/// Within 3 of the clear colour in every channel.
pub fn is_background(p: [u8; 3]) -> bool {
    p.iter()
        .zip(background_rgb())
        .all(|(a, b)| a.abs_diff(b) <= 3)
}

/// The cream body colour, lit from any side: warm (r ≥ g ≥ b, b clearly lower), bright.
pub fn is_body(p: [u8; 3]) -> bool {
    let [r, g, b] = p.map(i32::from);
    r >= 120 && r >= g - 4 && g >= b + 6 && r - b >= 12 && r - b <= 70 && r - g <= 24
}

/// The share of the frame's pixels that `predicate` accepts.
pub fn fraction(rgba: &[u8], predicate: impl Fn([u8; 3]) -> bool) -> f64 {
    let count = rgba
        .chunks_exact(4)
        .filter(|p| predicate([p[0], p[1], p[2]]))
        .count();
    count as f64 / (rgba.len() / 4) as f64
}

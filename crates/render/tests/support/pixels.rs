//! Pixel look-ups in tightly packed RGBA8 frames of the offscreen renders, shared by the native
//! golden-image tests and the browser tests.
#![allow(dead_code)]

use glam::Vec2;

/// The size of every test render (width a multiple of 64).
pub const RENDER_PX: (u32, u32) = (256, 192);

/// The RGB of pixel (x, y), `None` outside the frame.
pub fn pixel(rgba: &[u8], x: i64, y: i64) -> Option<[u8; 3]> {
    let (w, h) = (i64::from(RENDER_PX.0), i64::from(RENDER_PX.1));
    ((0..w).contains(&x) && (0..h).contains(&y)).then(|| {
        let i = ((y * w + x) * 4) as usize;
        [rgba[i], rgba[i + 1], rgba[i + 2]]
    })
}

/// Pixels within `radius_px` (a square) of `centre`.
pub fn window(rgba: &[u8], centre: Vec2, radius_px: i64) -> Vec<[u8; 3]> {
    let (cx, cy) = (centre.x.round() as i64, centre.y.round() as i64);
    (cy - radius_px..=cy + radius_px)
        .flat_map(|y| (cx - radius_px..=cx + radius_px).map(move |x| (x, y)))
        .filter_map(|(x, y)| pixel(rgba, x, y))
        .collect()
}

//! A small indexed-colour rasteriser for the gallery: filled discs, thick lines, rectangles,
//! text in an 8 × 8 bitmap font (`font8x8`), and the PNG and GIF encoders.
//!
//! Why not plotters' bitmap backend: it encodes through the `image` crate and draws text with
//! the system's fonts (a fresh machine may have none); the gallery needs discs, lines and a
//! few labels, and a 256-colour palette keeps both the PNGs and the GIFs small. The palette:
//! a few greys, then [`LEVELS`] steps of the viridis map at each of [`SHADES`] brightnesses
//! (the darker copies give 3D pictures their depth).

use font8x8::UnicodeFonts;

/// Background.
pub const WHITE: u8 = 0;
/// Text.
pub const BLACK: u8 = 1;
/// Walls.
pub const WALL: u8 = 2;
/// Frames and faint guides.
pub const LIGHT: u8 = 3;
/// Secondary text.
pub const GREY: u8 = 4;
/// Steps of the colour map.
pub const LEVELS: usize = 48;
/// Brightnesses of each step (1 = full, darker after).
pub const SHADES: usize = 5;
const FIRST: usize = 16;

/// Viridis at nine equally spaced points (the matplotlib map's published anchors).
const VIRIDIS: [[f64; 3]; 9] = [
    [68.0, 1.0, 84.0],
    [71.0, 44.0, 122.0],
    [59.0, 81.0, 139.0],
    [44.0, 113.0, 142.0],
    [33.0, 144.0, 141.0],
    [39.0, 173.0, 129.0],
    [92.0, 200.0, 99.0],
    [170.0, 220.0, 50.0],
    [253.0, 231.0, 37.0],
];

/// The palette, 256 RGB triples.
pub fn palette() -> Vec<u8> {
    let mut p = vec![0u8; 768];
    let greys: [[u8; 3]; 5] = [[255, 255, 255], [20, 20, 20], [90, 90, 90], [215, 215, 215], [120, 120, 120]];
    for (k, g) in greys.iter().enumerate() {
        p[3 * k..3 * k + 3].copy_from_slice(g);
    }
    for shade in 0..SHADES {
        let bright = 1.0 - 0.14 * shade as f64;
        for level in 0..LEVELS {
            let s = level as f64 / (LEVELS - 1) as f64 * 8.0;
            let (k, f) = ((s.floor() as usize).min(7), s - (s.floor()).min(7.0));
            let at = 3 * (FIRST + shade * LEVELS + level);
            for c in 0..3 {
                let v = VIRIDIS[k][c] + f * (VIRIDIS[k + 1][c] - VIRIDIS[k][c]);
                p[at + c] = (v * bright).round().clamp(0.0, 255.0) as u8;
            }
        }
    }
    p
}

/// The palette index of `v` (clamped to [0, 1]) on the colour map, at brightness `shade`.
pub fn colour(v: f64, shade: usize) -> u8 {
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
    let level = (v * (LEVELS - 1) as f64).round() as usize;
    (FIRST + shade.min(SHADES - 1) * LEVELS + level) as u8
}

/// A picture of palette indices, row by row from the top.
#[derive(Clone, Debug)]
pub struct Canvas {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `width × height` palette indices.
    pub px: Vec<u8>,
}

impl Canvas {
    /// A white canvas.
    pub fn new(width: usize, height: usize) -> Self {
        Self { width, height, px: vec![WHITE; width * height] }
    }

    fn set(&mut self, x: i64, y: i64, c: u8) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.px[y as usize * self.width + x as usize] = c;
        }
    }

    /// A filled disc of radius `r` pixels about (`cx`, `cy`); at least one pixel.
    pub fn disc(&mut self, cx: f64, cy: f64, r: f64, c: u8) {
        let r = r.max(0.5);
        let (x0, x1) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
        let (y0, y1) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    self.set(x, y, c);
                }
            }
        }
        if x1 - x0 <= 1 {
            self.set(cx.floor() as i64, cy.floor() as i64, c);
        }
    }

    /// A line `width` pixels thick, as discs half a pixel apart.
    pub fn line(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), width: f64, c: u8) {
        let n = (((x1 - x0).hypot(y1 - y0)) * 2.0).ceil().max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            self.disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), 0.5 * width, c);
        }
    }

    /// A filled rectangle, corners included.
    pub fn rect(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: u8) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.set(x, y, c);
            }
        }
    }

    /// `s` with its top-left corner at (`x`, `y`), each font pixel `scale` pixels wide; a
    /// character the font lacks is a blank. Returns the width drawn.
    pub fn text(&mut self, x: i64, y: i64, s: &str, c: u8, scale: i64) -> i64 {
        let mut at = x;
        for ch in s.chars() {
            let glyph = font8x8::BASIC_FONTS.get(ch).or_else(|| font8x8::LATIN_FONTS.get(ch)).unwrap_or([0; 8]);
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits >> col & 1 == 1 {
                        let (px, py) = (at + col * scale, y + row as i64 * scale);
                        self.rect((px, py), (px + scale - 1, py + scale - 1), c);
                    }
                }
            }
            at += 8 * scale;
        }
        at - x
    }

    /// `other` copied with its top-left corner at (`x`, `y`).
    pub fn blit(&mut self, other: &Canvas, x: usize, y: usize) {
        for row in 0..other.height.min(self.height.saturating_sub(y)) {
            let w = other.width.min(self.width.saturating_sub(x));
            let to = (y + row) * self.width + x;
            self.px[to..to + w].copy_from_slice(&other.px[row * other.width..row * other.width + w]);
        }
    }

    /// A horizontal colour bar at (`x`, `y`), `w × h` pixels, labelled `label lo … hi`.
    pub fn colour_bar(&mut self, (x, y): (i64, i64), (w, h): (i64, i64), label: &str, (lo, hi): (f64, f64)) {
        let at = x + self.text(x, y + (h - 8) / 2, &format!("{label} {}", short(lo)), BLACK, 1) + 6;
        for k in 0..w {
            self.rect((at + k, y), (at + k, y + h - 1), colour(k as f64 / (w - 1) as f64, 0));
        }
        self.text(at + w + 6, y + (h - 8) / 2, &short(hi), BLACK, 1);
    }

    /// The canvas as an indexed PNG.
    pub fn png(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
            enc.set_color(png::ColorType::Indexed);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_palette(palette());
            enc.set_compression(png::Compression::High);
            let mut w = enc.write_header().map_err(|e| e.to_string())?;
            w.write_image_data(&self.px).map_err(|e| e.to_string())?;
        }
        Ok(out)
    }
}

/// `v` in at most four significant digits, without trailing zeros.
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let digits = (3 - v.abs().log10().floor() as i64).clamp(0, 6) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

/// An animated GIF of equally sized canvases, looping, `delay` hundredths of a second a frame.
pub fn gif(frames: &[Canvas], delay: u16) -> Result<Vec<u8>, String> {
    let first = frames.first().ok_or("no frames")?;
    let mut out = Vec::new();
    {
        let pal = palette();
        let mut enc =
            gif::Encoder::new(&mut out, first.width as u16, first.height as u16, &pal).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(|e| e.to_string())?;
        for f in frames {
            let mut frame = gif::Frame::from_indexed_pixels(f.width as u16, f.height as u16, f.px.clone(), None);
            frame.delay = delay;
            enc.write_frame(&frame).map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_map_runs_from_dark_purple_to_yellow_and_shades_darken() {
        let p = palette();
        let rgb = |i: u8| [p[3 * i as usize], p[3 * i as usize + 1], p[3 * i as usize + 2]];
        assert_eq!(rgb(colour(0.0, 0)), [68, 1, 84]);
        assert_eq!(rgb(colour(1.0, 0)), [253, 231, 37]);
        assert_eq!(rgb(colour(f64::NAN, 0)), rgb(colour(0.0, 0)));
        let (full, dark) = (rgb(colour(0.5, 0)), rgb(colour(0.5, SHADES - 1)));
        assert!((0..3).all(|c| dark[c] < full[c]), "{full:?} {dark:?}");
        assert_eq!(colour(1.0, SHADES - 1) as usize, 255);
    }

    #[test]
    fn a_disc_covers_its_area_and_text_draws_pixels() {
        let mut c = Canvas::new(40, 40);
        c.disc(20.0, 20.0, 10.0, BLACK);
        let n = c.px.iter().filter(|&&v| v == BLACK).count() as f64;
        assert!((n / (std::f64::consts::PI * 100.0) - 1.0).abs() < 0.05, "{n}");
        let mut t = Canvas::new(40, 10);
        assert_eq!(t.text(0, 0, "t=1", BLACK, 1), 24);
        assert!(t.px.contains(&BLACK));
    }

    #[test]
    fn short_numbers_lose_their_trailing_zeros() {
        assert_eq!(short(2.0), "2");
        assert_eq!(short(0.125), "0.125");
        assert_eq!(short(1234.6), "1235");
        assert_eq!(short(0.0), "0");
    }

    #[test]
    fn the_encoders_write_their_signatures() {
        let c = Canvas::new(8, 4);
        assert_eq!(&c.png().unwrap()[1..4], b"PNG");
        assert_eq!(&gif(&[c.clone(), c], 10).unwrap()[..6], b"GIF89a");
    }
}

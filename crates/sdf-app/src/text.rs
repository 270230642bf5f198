//! The 8x8 bitmap font (font8x8) as rectangles: the one piece of text layout that chapter
//! overlays and the `sdf` plots share. Drawing stays with the caller (tiny-skia there).

use font8x8::UnicodeFonts;

/// The 8x8 glyph of `c` (basic Latin, Latin-1, Greek and box drawing), if the font has one.
#[must_use]
pub fn glyph(c: char) -> Option<[u8; 8]> {
    font8x8::BASIC_FONTS
        .get(c)
        .or_else(|| font8x8::LATIN_FONTS.get(c))
        .or_else(|| font8x8::GREEK_FONTS.get(c))
        .or_else(|| font8x8::BOX_FONTS.get(c))
}

/// Every horizontal run of set pixels in the glyphs of `text`, as
/// `(char index, first column, end column, row)` in glyph units (8 per character). Merging a
/// row's adjacent pixels into one run keeps the number of rectangles to fill small.
pub fn glyph_runs(text: &str) -> impl Iterator<Item = (usize, u32, u32, usize)> + '_ {
    text.chars()
        .enumerate()
        .filter_map(|(i, c)| glyph(c).map(|g| (i, g)))
        .flat_map(|(i, g)| {
            g.into_iter().enumerate().flat_map(move |(row, bits)| {
                let mut runs = Vec::new();
                let mut col = 0u32;
                while col < 8 {
                    if bits & (1 << col) == 0 {
                        col += 1;
                        continue;
                    }
                    let start = col;
                    while col < 8 && bits & (1 << col) != 0 {
                        col += 1;
                    }
                    runs.push((i, start, col, row));
                }
                runs
            })
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_cover_exactly_the_set_pixels() {
        for text in ["A", "Hi!", "é ✓ ─", ""] {
            let mut from_runs = std::collections::HashSet::new();
            for (i, c0, c1, row) in glyph_runs(text) {
                assert!(c0 < c1 && c1 <= 8 && row < 8);
                for c in c0..c1 {
                    assert!(from_runs.insert((i, c, row)), "runs overlap");
                }
            }
            let mut set = std::collections::HashSet::new();
            for (i, ch) in text.chars().enumerate() {
                for (row, bits) in glyph(ch).unwrap_or([0; 8]).iter().enumerate() {
                    for c in 0..8 {
                        if bits & (1 << c) != 0 {
                            set.insert((i, c, row));
                        }
                    }
                }
            }
            assert_eq!(from_runs, set, "{text}");
        }
        assert!(glyph_runs("A").count() > 0);
    }
}

//! A figure's size, the type it is set in, and its PNG rendering.
//!
//! Every chart is one figure size whatever its legend says ([`FigureSize::DEFAULT`], 960 × 600
//! shown pixels), so that a report's figures tile. The type is sized for a 16 cm column: at
//! the default size the smallest text (tick labels and the legend) is 18 shown pixels, 1.875 %
//! of the width, about 8.5 pt when the figure is printed 16 cm wide. A figure of another size
//! sets its type in proportion (see [`FigureSize::type_scale`]).
//!
//! The PNG is drawn in-process by resvg with the one font bundled in the crate, DejaVu Sans
//! (`fonts/DejaVuSans.ttf`, its licence in `fonts/LICENSE-DejaVu.txt`), and no system font, so
//! that every machine draws the same pixels.

use std::sync::{Arc, LazyLock};

use resvg::usvg;

use super::ChartError;

/// The bundled font: DejaVu Sans 2.37 (Bitstream Vera licence, DejaVu's changes in the public
/// domain), which has every symbol the charts write (φ, τ, θ, ₘ, ⁿ, ⁺, ², ×, …).
pub(crate) const FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// The font family the SVG names: the bundled font first, so that a browser that has it
/// installed draws what the PNG shows, then any sans-serif.
pub(crate) const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

/// A chart's shown size in pixels: the SVG's width and height (its viewBox is 4 times larger,
/// the scale the chart is drawn at), and half the PNG's pixels in each direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureSize {
    width: u32,
    height: u32,
}

impl Default for FigureSize {
    fn default() -> FigureSize {
        FigureSize::DEFAULT
    }
}

impl std::fmt::Display for FigureSize {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}x{}", self.width, self.height)
    }
}

impl FigureSize {
    /// Every chart's size unless asked otherwise: 960 × 600 shown pixels (16:10).
    pub const DEFAULT: FigureSize = FigureSize {
        width: 960,
        height: 600,
    };

    /// The allowed widths in shown pixels: below 480 the axes' titles no longer fit beside
    /// the plot, above 3840 the PNG (twice as wide) would pass 7680 pixels.
    pub const WIDTHS: std::ops::RangeInclusive<u32> = 480..=3840;

    /// The allowed heights in shown pixels, for the same reasons as [`FigureSize::WIDTHS`].
    pub const HEIGHTS: std::ops::RangeInclusive<u32> = 300..=2400;

    /// A size of `width` × `height` shown pixels, each within its range.
    ///
    /// ```
    /// use bekker_charts::FigureSize;
    /// assert_eq!(FigureSize::new(1200, 750)?.to_string(), "1200x750");
    /// assert!(FigureSize::new(100, 600).is_err());
    /// # Ok::<(), bekker_charts::ChartError>(())
    /// ```
    pub fn new(width: u32, height: u32) -> Result<FigureSize, ChartError> {
        if FigureSize::WIDTHS.contains(&width) && FigureSize::HEIGHTS.contains(&height) {
            Ok(FigureSize { width, height })
        } else {
            Err(ChartError::Size {
                asked: format!("{width}x{height}"),
            })
        }
    }

    /// The size written as `WIDTHxHEIGHT` (`960x600`; an upper-case `X` or `×` too).
    ///
    /// ```
    /// use bekker_charts::FigureSize;
    /// assert_eq!(FigureSize::parse("1920x1200")?.width(), 1920);
    /// assert!(FigureSize::parse("960").is_err());
    /// # Ok::<(), bekker_charts::ChartError>(())
    /// ```
    pub fn parse(text: &str) -> Result<FigureSize, ChartError> {
        let refused = || ChartError::Size {
            asked: text.to_owned(),
        };
        let (w, h) = text
            .trim()
            .split_once(['x', 'X', '×'])
            .ok_or_else(refused)?;
        let number = |t: &str| t.trim().parse::<u32>().map_err(|_| refused());
        FigureSize::new(number(w)?, number(h)?).map_err(|_| refused())
    }

    /// The width in shown pixels.
    pub fn width(self) -> u32 {
        self.width
    }

    /// The height in shown pixels.
    pub fn height(self) -> u32 {
        self.height
    }

    /// How much larger than at the default size the type and the lines are drawn: the
    /// smaller of the two sides' ratios to 960 × 600, so that text fits both ways and a
    /// figure of the default's proportions is the default scaled.
    pub fn type_scale(self) -> f64 {
        let (w, h) = (f64::from(self.width), f64::from(self.height));
        (w / f64::from(FigureSize::DEFAULT.width)).min(h / f64::from(FigureSize::DEFAULT.height))
    }
}

/// The bundled font alone, loaded once: the PNG never depends on the machine's fonts.
static FONTS: LazyLock<usvg::FontdbResolver> = LazyLock::new(|| {
    usvg::FontdbResolver::new(|| {
        let mut db = usvg::fontdb::Database::new();
        db.load_font_source(usvg::fontdb::Source::Binary(Arc::new(FONT)));
        db.set_sans_serif_family("DejaVu Sans");
        db
    })
});

/// An SVG document of this crate as a PNG of `pixels` = (width, height), the picture scaled
/// to fill it, on white.
pub(crate) fn png(svg: &str, pixels: (u32, u32), title: &str) -> Result<Vec<u8>, ChartError> {
    let fail = |reason: String| ChartError::Draw {
        title: title.to_owned(),
        reason,
    };
    let resolvers = usvg::Resolvers {
        font: &*FONTS,
        ..usvg::Resolvers::default()
    };
    let options = usvg::Options {
        font_family: "DejaVu Sans".to_owned(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers).map_err(|e| fail(e.to_string()))?;
    let mut pixmap = resvg::tiny_skia::Pixmap::new(pixels.0, pixels.1)
        .ok_or_else(|| fail(format!("no {}x{} picture", pixels.0, pixels.1)))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    let size = tree.size();
    let transform = resvg::tiny_skia::Transform::from_scale(
        pixels.0 as f32 / size.width(),
        pixels.1 as f32 / size.height(),
    );
    resvg::render(&tree, transform, &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| fail(e.to_string()))
}

/// The width of `text` in DejaVu Sans at a font size of `size`, estimated from the advance
/// widths of its kinds of character (within a few per cent for the charts' texts): what the
/// layout needs to wrap a title and size a legend without measuring glyphs.
pub(crate) fn text_width(text: &str, size: f64) -> f64 {
    let em: f64 = text
        .chars()
        .map(|c| match c {
            ' ' => 0.32,
            'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' | 'I' => 0.28,
            '(' | ')' | '[' | ']' | '{' | '}' | '/' | '\\' | 'f' | 't' | 'r' => 0.39,
            '0'..='9' | '+' | '=' | '<' | '>' | '×' | '%' | '-' | '−' => 0.64,
            'm' | 'w' | 'M' | 'W' => 0.93,
            'A'..='Z' => 0.72,
            'a'..='z' => 0.6,
            'ⁿ' | '⁺' | '⁻' | '⁰'..='⁹' | '¹' | '²' | '³' | '₀'..='₉' | 'ₘ' => {
                0.4
            }
            _ => 0.62,
        })
        .sum();
    em * size
}

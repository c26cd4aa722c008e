//! A page being drawn: millimetres from the top-left corner, text in the
//! base-14 Helvetica (no font file needed to render), lines and rectangles.
//! Turned into printpdf operations at the end.

use printpdf::{
    BuiltinFont, Color, Greyscale, Line, LinePoint, Mm, Op, PaintMode, PdfFontHandle, Point,
    Polygon, PolygonRing, Pt, Rgb, TextItem, WindingOrder,
};

/// A4 portrait, mm.
pub const PAGE_W_MM: f64 = 210.0;
/// A4 portrait, mm.
pub const PAGE_H_MM: f64 = 297.0;
/// Page margin, mm.
pub const MARGIN_MM: f64 = 15.0;

/// Helvetica advance widths for ASCII 32..=126, thousandths of the font size
/// (Adobe's Helvetica AFM). Used to right-align numbers and to fit text.
const HELVETICA_WIDTHS: [u16; 95] = [
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278, // ' '../
    556, 556, 556, 556, 556, 556, 556, 556, 556, 556, // 0-9
    278, 278, 584, 584, 584, 556, 1015, // :;<=>?@
    667, 667, 722, 722, 667, 611, 778, 722, 278, 500, 667, 556, 833, 722, 778, 667, 778, 722, 667,
    611, 722, 667, 944, 667, 667, 611, // A-Z
    278, 278, 278, 469, 556, 333, // [\]^_`
    556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500, 222, 833, 556, 556, 556, 556, 333, 500,
    278, 556, 500, 722, 500, 500, 500, // a-z
    334, 260, 334, 584, // {|}~
];

/// Width of `text` in Helvetica at `size_pt`, mm (bold is about 5 % wider).
pub fn text_width_mm(text: &str, size_pt: f64) -> f64 {
    let units: f64 = text
        .chars()
        .map(|c| match c as u32 {
            cp @ 32..=126 => f64::from(HELVETICA_WIDTHS[(cp - 32) as usize]),
            _ => 556.0,
        })
        .sum();
    units / 1000.0 * size_pt * 25.4 / 72.0
}

/// `text` with every character the base-14 fonts' WinAnsi encoding lacks
/// spelled in ASCII.
pub fn winansi(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            ' '..='~' | '\u{A0}'..='\u{FF}' => s.push(c),
            '\u{2013}' | '\u{2014}' | '\u{2212}' => s.push('-'),
            '\u{2264}' => s.push_str("<="),
            '\u{2265}' => s.push_str(">="),
            '\u{2248}' => s.push('~'),
            '\u{2192}' => s.push_str("->"),
            '\u{22C5}' => s.push('\u{B7}'),
            _ => s.push('?'),
        }
    }
    s
}

/// Text weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weight {
    /// Helvetica.
    Regular,
    /// Helvetica-Bold.
    Bold,
}

/// Horizontal anchoring of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// `x` is the left end.
    Left,
    /// `x` is the centre.
    Centre,
    /// `x` is the right end.
    Right,
}

/// A page's drawing operations.
#[derive(Debug, Default)]
pub struct Page {
    ops: Vec<Op>,
}

fn pt(x_mm: f64, y_mm_from_top: f64) -> Point {
    Point::new(Mm(x_mm as f32), Mm((PAGE_H_MM - y_mm_from_top) as f32))
}

fn grey(level: f64) -> Color {
    Color::Greyscale(Greyscale {
        percent: level as f32,
        icc_profile: None,
    })
}

impl Page {
    /// An empty page.
    pub fn new() -> Self {
        Self::default()
    }

    /// The operations drawn so far.
    pub fn into_ops(self) -> Vec<Op> {
        self.ops
    }

    /// Text at `(x, y)` mm (y from the top, the baseline), in black.
    pub fn text(&mut self, x: f64, y: f64, size_pt: f64, weight: Weight, align: Align, text: &str) {
        let text = winansi(text);
        let w = text_width_mm(&text, size_pt) * if weight == Weight::Bold { 1.05 } else { 1.0 };
        let x0 = match align {
            Align::Left => x,
            Align::Centre => x - 0.5 * w,
            Align::Right => x - w,
        };
        let font = match weight {
            Weight::Regular => BuiltinFont::Helvetica,
            Weight::Bold => BuiltinFont::HelveticaBold,
        };
        self.ops.extend([
            Op::StartTextSection,
            Op::SetFillColor { col: grey(0.0) },
            Op::SetFont {
                font: PdfFontHandle::Builtin(font),
                size: Pt(size_pt as f32),
            },
            Op::SetTextCursor { pos: pt(x0, y) },
            Op::ShowText {
                items: vec![TextItem::Text(text)],
            },
            Op::EndTextSection,
        ]);
    }

    /// Sets the stroke: width in mm, grey level (0 black, 1 white).
    pub fn stroke(&mut self, width_mm: f64, grey_level: f64) {
        self.ops.push(Op::SetOutlineThickness {
            pt: Pt((width_mm * 72.0 / 25.4) as f32),
        });
        self.ops.push(Op::SetOutlineColor {
            col: grey(grey_level),
        });
    }

    /// Sets the stroke colour (RGB, 0..1).
    pub fn stroke_rgb(&mut self, width_mm: f64, rgb: [f64; 3]) {
        self.ops.push(Op::SetOutlineThickness {
            pt: Pt((width_mm * 72.0 / 25.4) as f32),
        });
        self.ops.push(Op::SetOutlineColor { col: rgb_col(rgb) });
    }

    /// A polyline through `points` (mm from the top-left).
    pub fn polyline(&mut self, points: &[(f64, f64)]) {
        if points.len() < 2 {
            return;
        }
        self.ops.push(Op::DrawLine {
            line: Line {
                points: points
                    .iter()
                    .map(|&(x, y)| LinePoint {
                        p: pt(x, y),
                        bezier: false,
                    })
                    .collect(),
                is_closed: false,
            },
        });
    }

    /// A straight line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64)) {
        self.polyline(&[a, b]);
    }

    /// A filled rectangle, top-left `(x, y)`, in RGB.
    pub fn fill_rect(&mut self, x: f64, y: f64, w: f64, h: f64, rgb: [f64; 3]) {
        let ring = [(x, y), (x + w, y), (x + w, y + h), (x, y + h)]
            .iter()
            .map(|&(a, b)| LinePoint {
                p: pt(a, b),
                bezier: false,
            })
            .collect();
        self.ops.push(Op::SetFillColor { col: rgb_col(rgb) });
        self.ops.push(Op::DrawPolygon {
            polygon: Polygon {
                rings: vec![PolygonRing { points: ring }],
                mode: PaintMode::Fill,
                winding_order: WindingOrder::NonZero,
            },
        });
    }

    /// A stroked rectangle outline, top-left `(x, y)`.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64) {
        self.polyline(&[(x, y), (x + w, y), (x + w, y + h), (x, y + h), (x, y)]);
    }
}

fn rgb_col(rgb: [f64; 3]) -> Color {
    Color::Rgb(Rgb {
        r: rgb[0] as f32,
        g: rgb[1] as f32,
        b: rgb[2] as f32,
        icc_profile: None,
    })
}

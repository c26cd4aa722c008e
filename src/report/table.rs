//! Tables that continue across pages, with the header repeated.

use super::page::{text_width_mm, Align, Page, Weight, MARGIN_MM, PAGE_H_MM, PAGE_W_MM};

/// A column: header, width in mm, alignment.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// Header text.
    pub header: &'static str,
    /// Width, mm.
    pub width_mm: f64,
    /// Alignment of the cells.
    pub align: Align,
}

/// Font size of table cells, pt.
const CELL_PT: f64 = 7.0;
/// Row height, mm.
const ROW_MM: f64 = 4.2;

/// `text` cut (with "...") to fit `width_mm` at `size_pt`.
pub fn fit(text: &str, width_mm: f64, size_pt: f64) -> String {
    if text_width_mm(text, size_pt) <= width_mm {
        return text.to_string();
    }
    let mut s: String = text.to_string();
    while !s.is_empty() && text_width_mm(&format!("{s}..."), size_pt) > width_mm {
        s.pop();
    }
    format!("{s}...")
}

/// Where drawing goes on: the pages so far and the next free height on the
/// last one, mm from the top.
pub struct Flow {
    /// Finished and current pages.
    pub pages: Vec<Page>,
    /// Next free y on the last page, mm.
    pub y: f64,
}

impl Flow {
    /// A flow starting on a fresh page.
    pub fn new() -> Self {
        Flow {
            pages: vec![Page::new()],
            y: MARGIN_MM + 5.0,
        }
    }
    /// The page being drawn.
    pub fn page(&mut self) -> &mut Page {
        let n = self.pages.len();
        &mut self.pages[n - 1]
    }
    /// Starts a new page.
    pub fn new_page(&mut self) {
        self.pages.push(Page::new());
        self.y = MARGIN_MM + 5.0;
    }
    /// Makes room for `h` mm, starting a new page when it does not fit.
    pub fn room(&mut self, h: f64) {
        if self.y + h > PAGE_H_MM - MARGIN_MM {
            self.new_page();
        }
    }
    /// A section heading.
    pub fn heading(&mut self, text: &str) {
        self.room(14.0);
        let y = self.y + 4.0;
        self.page()
            .text(MARGIN_MM, y, 12.0, Weight::Bold, Align::Left, text);
        self.y += 8.0;
    }
    /// A line of body text.
    pub fn para(&mut self, text: &str) {
        self.room(5.0);
        let y = self.y + 3.0;
        let t = fit(text, PAGE_W_MM - 2.0 * MARGIN_MM, 8.0);
        self.page()
            .text(MARGIN_MM, y, 8.0, Weight::Regular, Align::Left, &t);
        self.y += 4.5;
    }

    /// A table; rows that do not fit continue on the next page under a
    /// repeated header.
    pub fn table(&mut self, title: &str, cols: &[Column], rows: &[Vec<String>]) {
        self.room(ROW_MM * 3.0 + 6.0);
        let mut first = true;
        let mut i = 0;
        while i < rows.len() || first {
            let caption = if first {
                title.to_string()
            } else {
                format!("{title} (continued)")
            };
            self.caption_and_header(&caption, cols);
            first = false;
            while i < rows.len() && self.y + ROW_MM <= PAGE_H_MM - MARGIN_MM {
                self.row(cols, &rows[i], Weight::Regular, i % 2 == 1);
                i += 1;
            }
            if i < rows.len() {
                self.new_page();
            }
        }
        self.y += 3.0;
    }

    fn caption_and_header(&mut self, caption: &str, cols: &[Column]) {
        let y = self.y + 3.5;
        self.page()
            .text(MARGIN_MM, y, 9.0, Weight::Bold, Align::Left, caption);
        self.y += 5.5;
        let headers: Vec<String> = cols.iter().map(|c| c.header.to_string()).collect();
        self.row(cols, &headers, Weight::Bold, false);
        let (x0, x1) = (
            MARGIN_MM,
            MARGIN_MM + cols.iter().map(|c| c.width_mm).sum::<f64>(),
        );
        let y = self.y - 0.8;
        let page = self.page();
        page.stroke(0.25, 0.0);
        page.line((x0, y), (x1, y));
    }

    fn row(&mut self, cols: &[Column], cells: &[String], weight: Weight, shade: bool) {
        let total: f64 = cols.iter().map(|c| c.width_mm).sum();
        let y = self.y;
        let page = self.page();
        if shade {
            page.fill_rect(MARGIN_MM, y, total, ROW_MM, [0.94, 0.95, 0.97]);
        }
        let mut x = MARGIN_MM;
        for (c, cell) in cols.iter().zip(cells) {
            let t = fit(cell, c.width_mm - 1.5, CELL_PT);
            let (tx, al) = match c.align {
                Align::Left => (x + 0.8, Align::Left),
                Align::Centre => (x + 0.5 * c.width_mm, Align::Centre),
                Align::Right => (x + c.width_mm - 0.8, Align::Right),
            };
            page.text(tx, y + ROW_MM - 1.2, CELL_PT, weight, al, &t);
            x += c.width_mm;
        }
        self.y += ROW_MM;
    }
}

impl Default for Flow {
    fn default() -> Self {
        Self::new()
    }
}

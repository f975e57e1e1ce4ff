//! Text: anchored, bold, italic or vertical labels (markup allowed), and the plotters text style.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use super::Area;
use crate::error::PlotError;
use crate::markup;

/// Horizontal anchor.
#[derive(Debug, Clone, Copy)]
pub(crate) enum H {
    Left,
    Center,
    Right,
}

/// Vertical anchor.
#[derive(Debug, Clone, Copy)]
pub(crate) enum V {
    Top,
    Center,
    Bottom,
}

/// A text to draw.
#[derive(Debug, Clone)]
pub(crate) struct Txt<'s> {
    pub s: &'s str,
    pub px: f64,
    pub color: RGBColor,
    pub h: H,
    pub v: V,
    pub bold: bool,
    pub italic: bool,
    /// Rotated by 270° (reads bottom to top).
    pub vertical: bool,
}

impl<'s> Txt<'s> {
    /// Black text of size `px`, anchored left/centre.
    pub fn new(s: &'s str, px: f64) -> Self {
        Txt {
            s,
            px,
            color: BLACK,
            h: H::Left,
            v: V::Center,
            bold: false,
            italic: false,
            vertical: false,
        }
    }
    pub fn color(mut self, c: RGBColor) -> Self {
        self.color = c;
        self
    }
    pub fn anchor(mut self, h: H, v: V) -> Self {
        self.h = h;
        self.v = v;
        self
    }
    pub fn bold(mut self) -> Self {
        self.bold = true;
        self
    }
    pub fn italic(mut self) -> Self {
        self.italic = true;
        self
    }
    pub fn vertical(mut self) -> Self {
        self.vertical = true;
        self
    }
    /// Estimated width, px.
    pub fn width(&self) -> f64 {
        markup::text_width(self.s, self.px) * if self.bold { 1.12 } else { 1.0 }
    }

    /// Draw at pixel position `at`.
    pub fn draw(&self, area: &Area, at: (i32, i32)) -> Result<(), PlotError> {
        let style = text_style(self.px, self.color, self.bold, self.italic)
            .pos(Pos::new(
                match self.h {
                    H::Left => HPos::Left,
                    H::Center => HPos::Center,
                    H::Right => HPos::Right,
                },
                match self.v {
                    V::Top => VPos::Top,
                    V::Center => VPos::Center,
                    V::Bottom => VPos::Bottom,
                },
            ))
            .transform(if self.vertical {
                FontTransform::Rotate270
            } else {
                FontTransform::None
            });
        area.draw(&Text::new(self.s.to_string(), at, style))?;
        Ok(())
    }
}

/// A plotters text style of `px` SVG pixels (plotters divides sizes by 1.24 when writing SVG).
pub(crate) fn text_style(px: f64, color: RGBColor, bold: bool, italic: bool) -> TextStyle<'static> {
    let style = if bold {
        FontStyle::Bold
    } else if italic {
        FontStyle::Italic
    } else {
        FontStyle::Normal
    };
    TextStyle {
        font: ("sans-serif", px * 1.24, style).into_font(),
        color: color.to_backend_color(),
        pos: Pos::new(HPos::Left, VPos::Top),
    }
}

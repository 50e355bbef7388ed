//! The figures of the report, each a [`Figure`] that renders to SVG and PNG:
//! the class-distribution plot (Figs. 10/11), the Gantt chart (Fig. 1(c)),
//! the ASSOC_TABLE heat map, the scatter plots of Figs. 12–14 and the
//! spherical array (Fig. 16).
//!
//! Every data mark (one class bar per run of equal labels, one Gantt bar per
//! aspect piece, one heat-map cell per non-zero count, one point per data
//! set, one sphere cell per site) is drawn with opacity [`DATA_ALPHA`], so
//! the marks can be counted in the SVG.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::model::{DataSetPoint, ObjectView, SphereView};
use super::raster::text_width;
use super::style::{class_colour, font, no_data, Figure, DATA_ALPHA, FONT, MISSING};
use crate::labels::FeatureVector;

type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Above this many classes the class axis shows indices only, not vectors.
pub const MAX_VECTOR_LABELS: usize = 16;

/// Half the height of a class bar, in class-index units.
const BAR_HALF_HEIGHT: f64 = 0.36;
/// Least half height of a class bar in pixels (many classes).
const MIN_BAR_HALF_PX: f64 = 2.0;
/// Pixels per class a panel grows to, up to 600 high.
const MIN_CLASS_PX: u32 = 6;
/// Pixels of a panel that are not plot area (caption, axis, margins).
const PANEL_CHROME: u32 = 84;

/// Runs of equal consecutive labels of a linear sequence (the flattened
/// circle): (start, length, label). `None` labels form runs too.
pub fn runs<T: PartialEq + Copy>(labels: &[T]) -> Vec<(usize, usize, T)> {
    crate::aag::candidates::linear_runs(labels)
        .iter()
        .map(|r| (r.start, r.len, r.class))
        .collect()
}

/// Index of `v` on a sorted class axis.
fn axis_index(axis: &[FeatureVector], v: &FeatureVector) -> usize {
    axis.binary_search(v).unwrap_or(0)
}

fn class_label(i: usize, axis: &[FeatureVector]) -> String {
    match axis.get(i) {
        Some(v) if axis.len() <= MAX_VECTOR_LABELS => format!("{i} {v}"),
        _ => format!("{i}"),
    }
}

/// The truth's step line: black, a little transparent so thin bars under
/// it stay visible.
const TRUTH: RGBAColor = RGBAColor(0, 0, 0, 0.7);

fn data_style(c: RGBColor) -> ShapeStyle {
    c.mix(DATA_ALPHA).filled()
}

/// Figs. 10/11: class index against site, raw data above, AAG output below,
/// the truth (when known) as a black step line over both.
pub struct ClassDistribution<'a> {
    /// The object.
    pub obj: &'a ObjectView,
    /// Width in pixels.
    pub width: u32,
    /// Height of each of the two panels in pixels.
    pub panel_height: u32,
}

impl<'a> ClassDistribution<'a> {
    /// With the default size: 1000 wide, each panel 300 high, taller for
    /// many classes (at least [`MIN_CLASS_PX`] per class, at most 600).
    pub fn new(obj: &'a ObjectView) -> Self {
        let nc = obj.class_axis().len() as u32;
        ClassDistribution {
            obj,
            width: 1000,
            panel_height: (PANEL_CHROME + MIN_CLASS_PX * nc).clamp(300, 600),
        }
    }
}

struct Panel<'a> {
    title: String,
    axis: &'a [FeatureVector],
    labels: Vec<Option<usize>>,
    truth: Option<Vec<usize>>,
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel<'_>) -> DrawResult<DB> {
    let g = p.labels.len() as f64;
    let nc = p.axis.len().max(1);
    let y_area = (0..p.axis.len())
        .map(|i| text_width(&class_label(i, p.axis), 12.0))
        .fold(14.0, f64::max) as u32
        + 30;
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 17))
        .margin(8)
        .margin_right(16)
        .x_label_area_size(34)
        .y_label_area_size(y_area)
        .build_cartesian_2d(0f64..g, -0.7f64..(nc as f64 - 0.3))?;
    let axis = p.axis;
    let fmt = move |y: &f64| {
        if (y - y.round()).abs() < 1e-6 && *y >= 0.0 {
            class_label(y.round() as usize, axis)
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(RGBColor(225, 225, 225))
        .y_labels(nc.min(25) + 1)
        .x_labels(11)
        .y_label_formatter(&fmt)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .x_desc("site")
        .y_desc("class index")
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 13))
        .draw()?;

    let plot_px = area.dim_in_pixel().1.saturating_sub(PANEL_CHROME).max(1) as f64;
    let half = BAR_HALF_HEIGHT.max(MIN_BAR_HALF_PX * nc as f64 / plot_px);
    let rs = runs(&p.labels);
    // Thin grey connectors between consecutive observed runs, so the bars
    // read as one class-distribution curve.
    let mut connectors = Vec::new();
    for w in rs.windows(2) {
        if let ((_, _, Some(a)), (s, _, Some(b))) = (w[0], w[1]) {
            connectors.push(PathElement::new(
                vec![(s as f64, a as f64), (s as f64, b as f64)],
                RGBColor(170, 170, 170),
            ));
        }
    }
    chart.draw_series(connectors)?;
    chart.draw_series(rs.iter().filter_map(|&(s, len, c)| {
        c.map(|c| {
            Rectangle::new(
                [
                    (s as f64, c as f64 - half),
                    ((s + len) as f64, c as f64 + half),
                ],
                data_style(class_colour(c)),
            )
        })
    }))?;
    let missing: Vec<usize> = p
        .labels
        .iter()
        .enumerate()
        .filter(|(_, l)| l.is_none())
        .map(|(j, _)| j)
        .collect();
    if !missing.is_empty() {
        chart
            .draw_series(
                missing
                    .iter()
                    .map(|&j| Cross::new((j as f64 + 0.5, -0.45), 4, MISSING.stroke_width(2))),
            )?
            .label(format!("missing site ({})", missing.len()))
            .legend(|(x, y)| Cross::new((x + 10, y), 4, MISSING.stroke_width(2)));
    }
    if let Some(t) = &p.truth {
        let pts: Vec<(f64, f64)> = t
            .iter()
            .enumerate()
            .flat_map(|(j, &c)| [(j as f64, c as f64), ((j + 1) as f64, c as f64)])
            .collect();
        chart
            .draw_series(LineSeries::new(pts, TRUTH.stroke_width(1)))?
            .label("truth")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], TRUTH.stroke_width(1)));
    }
    if !missing.is_empty() || p.truth.is_some() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 12))
            .draw()?;
    }
    Ok(())
}

impl Figure for ClassDistribution<'_> {
    fn size(&self) -> (u32, u32) {
        (self.width, 2 * self.panel_height)
    }

    fn name(&self) -> String {
        format!("class distribution of {}", self.obj.name)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let o = self.obj;
        let axis = o.class_axis();
        let truth: Option<Vec<usize>> = o
            .truth
            .as_ref()
            .map(|t| t.iter().map(|v| axis_index(&axis, v)).collect());
        let raw = Panel {
            title: format!("{}: raw aspect data ({} sites)", o.name, o.sites()),
            axis: &axis,
            labels: o
                .raw
                .iter()
                .map(|v| v.as_ref().map(|v| axis_index(&axis, v)))
                .collect(),
            truth: truth.clone(),
        };
        let cleaned = Panel {
            title: format!("{}: AAG output ({} aspects)", o.name, o.aspects.len()),
            axis: &axis,
            labels: o
                .cleaned
                .iter()
                .map(|v| Some(axis_index(&axis, v)))
                .collect(),
            truth,
        };
        let (top, bottom) = root.split_vertically(self.panel_height);
        draw_panel(&top, &raw)?;
        draw_panel(&bottom, &cleaned)?;
        Ok(())
    }
}

/// Fig. 1(c): one bar per aspect along the flattened circle, coloured by
/// class (an aspect that wraps past the last site is drawn in two pieces),
/// with a legend of the classes.
pub struct Gantt<'a> {
    /// The object.
    pub obj: &'a ObjectView,
    /// Width in pixels.
    pub width: u32,
}

const GANTT_STRIP: u32 = 64;
const GANTT_TOP: u32 = 34;
const GANTT_AXIS: u32 = 36;
const LEGEND_ROW: u32 = 22;
const LEGEND_ITEM_W: u32 = 150;
const GANTT_LEFT: i32 = 20;

impl<'a> Gantt<'a> {
    /// With the default width (1000).
    pub fn new(obj: &'a ObjectView) -> Self {
        Gantt { obj, width: 1000 }
    }

    /// The classes (axis indices) of the aspects, in axis order.
    fn legend(&self) -> Vec<usize> {
        let axis = self.obj.class_axis();
        let set: std::collections::BTreeSet<usize> = self
            .obj
            .aspects
            .iter()
            .filter_map(|a| self.obj.assoc.classes.get(a.class_index))
            .map(|v| axis_index(&axis, v))
            .collect();
        set.into_iter().collect()
    }

    fn per_row(&self) -> usize {
        ((self.width.saturating_sub(2 * GANTT_LEFT as u32)) / LEGEND_ITEM_W).max(1) as usize
    }

    /// The bars: (start site, end site, axis class, aspect id).
    pub fn pieces(&self) -> Vec<(usize, usize, usize, usize)> {
        let g = self.obj.sites();
        let axis = self.obj.class_axis();
        let mut out = Vec::new();
        for a in &self.obj.aspects {
            let c = self
                .obj
                .assoc
                .classes
                .get(a.class_index)
                .map(|v| axis_index(&axis, v))
                .unwrap_or(0);
            let end = a.start + a.extent;
            if end <= g {
                out.push((a.start, end, c, a.id));
            } else {
                out.push((a.start, g, c, a.id));
                out.push((0, end - g, c, a.id));
            }
        }
        out
    }
}

impl Figure for Gantt<'_> {
    fn size(&self) -> (u32, u32) {
        let rows = self.legend().len().div_ceil(self.per_row()) as u32;
        (
            self.width,
            GANTT_TOP + GANTT_STRIP + GANTT_AXIS + rows * LEGEND_ROW + 10,
        )
    }

    fn name(&self) -> String {
        format!("Gantt chart of {}", self.obj.name)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let o = self.obj;
        let g = o.sites().max(1) as f64;
        let axis = o.class_axis();
        root.draw_text(
            &format!(
                "{}: Gantt chart of the AAG ({} aspects)",
                o.name,
                o.aspects.len()
            ),
            &font(17.0).pos(Pos::new(HPos::Center, VPos::Top)),
            (self.width as i32 / 2, 8),
        )?;
        let x0 = GANTT_LEFT;
        let span = self.width as i32 - 2 * GANTT_LEFT;
        let px = |site: usize| x0 + ((site as f64 / g) * span as f64).round() as i32;
        let y0 = GANTT_TOP as i32;
        let y1 = y0 + GANTT_STRIP as i32;
        root.draw(&Rectangle::new(
            [(x0, y0), (x0 + span, y1)],
            RGBColor(245, 245, 245).filled(),
        ))?;
        for (s, e, c, id) in self.pieces() {
            let (a, b) = (px(s), px(e));
            root.draw(&Rectangle::new(
                [(a, y0), (b, y1)],
                data_style(class_colour(c)),
            ))?;
            root.draw(&Rectangle::new([(a, y0), (b, y1)], WHITE.stroke_width(1)))?;
            if b - a >= 26 {
                root.draw_text(
                    &format!("a{id}"),
                    &font(13.0).pos(Pos::new(HPos::Center, VPos::Center)),
                    ((a + b) / 2, (y0 + y1) / 2),
                )?;
            }
        }
        // Site axis: ticks every tenth of the circle.
        let ya = y1 + 4;
        for k in 0..=10 {
            let site = ((k as f64 / 10.0) * g).round() as usize;
            let x = px(site);
            root.draw(&PathElement::new(vec![(x, y1), (x, ya)], BLACK))?;
            root.draw_text(
                &format!("{site}"),
                &font(13.0).pos(Pos::new(HPos::Center, VPos::Top)),
                (x, ya + 2),
            )?;
        }
        root.draw_text(
            "site",
            &font(14.0).pos(Pos::new(HPos::Right, VPos::Top)),
            (x0 + span, ya + 16),
        )?;
        // Legend.
        let per_row = self.per_row();
        let ly = (GANTT_TOP + GANTT_STRIP + GANTT_AXIS) as i32;
        for (k, &c) in self.legend().iter().enumerate() {
            let x = x0 + (k % per_row) as i32 * LEGEND_ITEM_W as i32;
            let y = ly + (k / per_row) as i32 * LEGEND_ROW as i32;
            root.draw(&Rectangle::new(
                [(x, y + 3), (x + 14, y + 17)],
                class_colour(c).filled(),
            ))?;
            let label = match axis.get(c) {
                Some(v) => format!("{c} {v}"),
                None => format!("{c}"),
            };
            root.draw_text(
                &label,
                &font(14.0).pos(Pos::new(HPos::Left, VPos::Center)),
                (x + 19, y + 10),
            )?;
        }
        Ok(())
    }
}

/// The ASSOC_TABLE as a heat map: row = observed class, column = actual
/// class, shade = P(actual | observed) (the row-normalised count), the count
/// written in the cell when it fits.
pub struct AssocHeatMap<'a> {
    /// The object.
    pub obj: &'a ObjectView,
}

/// Target side of the cell grid in pixels.
const HEAT_GRID: u32 = 560;
/// Smallest heat-map cell (pixels) that gets row and column labels.
const MIN_LABELLED_CELL: i32 = 5;
/// Number of shades in the heat map's colour bar.
const COLOUR_BAR_STEPS: i32 = 40;

impl AssocHeatMap<'_> {
    fn cell(&self) -> u32 {
        let n = self.obj.assoc.classes.len().max(1) as u32;
        (HEAT_GRID / n).clamp(2, 34)
    }

    fn label_margin(&self) -> u32 {
        if (self.cell() as i32) < MIN_LABELLED_CELL {
            return 20;
        }
        let lp = self.label_px();
        self.obj
            .assoc
            .classes
            .iter()
            .enumerate()
            .map(|(i, v)| text_width(&format!("{i} {v}"), lp))
            .fold(20.0, f64::max) as u32
            + 10
    }

    fn label_px(&self) -> f64 {
        (self.cell() as f64 * 0.8).clamp(7.0, 12.0)
    }
}

impl Figure for AssocHeatMap<'_> {
    fn size(&self) -> (u32, u32) {
        let n = self.obj.assoc.classes.len() as u32;
        let grid = n * self.cell();
        let m = self.label_margin();
        (
            (m + 30 + grid + 110).max(420),
            (50 + m + grid + 20).max(200),
        )
    }

    fn name(&self) -> String {
        format!("ASSOC_TABLE heat map of {}", self.obj.name)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let a = &self.obj.assoc;
        let n = a.classes.len();
        let (w, _) = root.dim_in_pixel();
        root.draw_text(
            &format!(
                "{}: ASSOC_TABLE (row observed, column actual)",
                self.obj.name
            ),
            &font(16.0).pos(Pos::new(HPos::Center, VPos::Top)),
            (w as i32 / 2, 8),
        )?;
        if n == 0 {
            return no_data(root, "empty ASSOC_TABLE");
        }
        let cell = self.cell() as i32;
        let m = self.label_margin() as i32;
        let gx = m + 30;
        let gy = 50 + m;
        let at = (gx, gy, cell);
        self.draw_labels(root, at)?;
        self.draw_cells(root, at)?;
        self.draw_grid(root, at)?;
        self.draw_colour_bar(root, at)
    }
}

/// The parts of the heat map, drawn in this order; `(gx, gy, cell)` is
/// the grid's top-left corner and the side of a cell.
impl AssocHeatMap<'_> {
    /// Class labels of the rows and columns and the axis names.
    fn draw_labels<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (gx, gy, cell): (i32, i32, i32),
    ) -> DrawResult<DB> {
        let a = &self.obj.assoc;
        let n = a.classes.len();
        let m = self.label_margin() as i32;
        let lp = self.label_px();
        for (i, v) in a.classes.iter().enumerate() {
            if cell < MIN_LABELLED_CELL {
                break;
            }
            let label = format!("{i} {v}");
            // Row labels, right-aligned left of the grid.
            root.draw_text(
                &label,
                &font(lp).pos(Pos::new(HPos::Right, VPos::Center)),
                (gx - 4, gy + i as i32 * cell + cell / 2),
            )?;
            // Column labels, rotated, above the grid.
            root.draw_text(
                &label,
                &TextStyle::from((FONT, lp).into_font().transform(FontTransform::Rotate270))
                    .pos(Pos::new(HPos::Left, VPos::Center)),
                (gx + i as i32 * cell + cell / 2, gy - 4),
            )?;
        }
        root.draw_text(
            "observed",
            &TextStyle::from((FONT, 13).into_font().transform(FontTransform::Rotate270))
                .pos(Pos::new(HPos::Center, VPos::Center)),
            ((gx - m - 14).max(10), gy + (n as i32 * cell) / 2),
        )?;
        root.draw_text(
            "actual",
            &font(13.0).pos(Pos::new(HPos::Center, VPos::Top)),
            (gx + (n as i32 * cell) / 2, (gy - m - 18).max(28)),
        )?;
        Ok(())
    }

    /// One cell per (observed, actual) pair with a count, shaded by
    /// P(actual | observed), with its count when cells are large.
    fn draw_cells<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (gx, gy, cell): (i32, i32, i32),
    ) -> DrawResult<DB> {
        let a = &self.obj.assoc;
        for (r, row) in a.counts.iter().enumerate() {
            let total: f64 = row.iter().sum();
            for (c, &x) in row.iter().enumerate() {
                let (x0, y0) = (gx + c as i32 * cell, gy + r as i32 * cell);
                let rect = [(x0, y0), (x0 + cell, y0 + cell)];
                if x > 0.0 && total > 0.0 {
                    let p = x / total;
                    root.draw(&Rectangle::new(rect, data_style(heat_colour(p))))?;
                    if cell >= 24 {
                        let txt = if x.fract() == 0.0 {
                            format!("{x:.0}")
                        } else {
                            format!("{x:.1}")
                        };
                        let col = if p > 0.5 { WHITE } else { BLACK };
                        root.draw_text(
                            &txt,
                            &font((cell as f64 * 0.42).min(12.0))
                                .color(&col)
                                .pos(Pos::new(HPos::Center, VPos::Center)),
                            (x0 + cell / 2, y0 + cell / 2),
                        )?;
                    }
                }
            }
        }
        Ok(())
    }

    /// The grid lines.
    fn draw_grid<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (gx, gy, cell): (i32, i32, i32),
    ) -> DrawResult<DB> {
        let n = self.obj.assoc.classes.len();
        // Grid lines (n + 1 each way, not one outline per cell).
        let side = n as i32 * cell;
        for k in 0..=n as i32 {
            let g = RGBColor(225, 225, 225);
            root.draw(&PathElement::new(
                vec![(gx, gy + k * cell), (gx + side, gy + k * cell)],
                g,
            ))?;
            root.draw(&PathElement::new(
                vec![(gx + k * cell, gy), (gx + k * cell, gy + side)],
                g,
            ))?;
        }
        Ok(())
    }

    /// The colour bar of P(actual | observed) right of the grid.
    fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        (gx, gy, cell): (i32, i32, i32),
    ) -> DrawResult<DB> {
        let n = self.obj.assoc.classes.len();
        let bx = gx + n as i32 * cell + 24;
        let bh = (n as i32 * cell).max(100);
        for k in 0..COLOUR_BAR_STEPS {
            let p = 1.0 - (k as f64 + 0.5) / COLOUR_BAR_STEPS as f64;
            let ya = gy + k * bh / COLOUR_BAR_STEPS;
            let yb = gy + (k + 1) * bh / COLOUR_BAR_STEPS;
            root.draw(&Rectangle::new(
                [(bx, ya), (bx + 16, yb)],
                heat_colour(p).filled(),
            ))?;
        }
        root.draw(&Rectangle::new(
            [(bx, gy), (bx + 16, gy + bh)],
            BLACK.stroke_width(1),
        ))?;
        for (p, y) in [(1.0, gy), (0.5, gy + bh / 2), (0.0, gy + bh)] {
            root.draw_text(
                &format!("{p:.1}"),
                &font(11.0).pos(Pos::new(HPos::Left, VPos::Center)),
                (bx + 20, y),
            )?;
        }
        root.draw_text(
            "P(actual|obs.)",
            &TextStyle::from((FONT, 11).into_font().transform(FontTransform::Rotate90))
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (bx + 52, gy + bh / 2),
        )?;
        Ok(())
    }
}

/// White → dark blue for p in [0, 1] (square-root scale, so that small
/// association probabilities stay visible).
pub fn heat_colour(p: f64) -> RGBColor {
    let t = p.clamp(0.0, 1.0).sqrt();
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(247.0, 8.0), lerp(251.0, 48.0), lerp(255.0, 107.0))
}

/// One series of a scatter plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Point colour.
    pub colour: RGBColor,
    /// The points (non-finite points are skipped).
    pub points: Vec<(f64, f64)>,
}

/// A scatter plot (Figs. 12–14).
#[derive(Debug, Clone)]
pub struct Scatter {
    /// Title.
    pub title: String,
    /// x-axis description.
    pub x_desc: String,
    /// y-axis description.
    pub y_desc: String,
    /// The series.
    pub series: Vec<Series>,
    /// Width and height in pixels.
    pub size: (u32, u32),
}

fn padded_range(vals: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.08 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.1
    };
    (lo - pad)..(hi + pad)
}

fn draw_scatter<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, s: &Scatter) -> DrawResult<DB> {
    area.fill(&WHITE)?;
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let all: Vec<(f64, f64)> = s
        .series
        .iter()
        .flat_map(|se| se.points.iter().copied())
        .filter(finite)
        .collect();
    let xr = padded_range(all.iter().map(|p| p.0));
    let yr = padded_range(all.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(&s.title, (FONT, 18))
        .margin(10)
        .margin_right(18)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(xr, yr)?;
    chart
        .configure_mesh()
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(220, 220, 220))
        .x_labels(6)
        .y_labels(6)
        .x_desc(s.x_desc.as_str())
        .y_desc(s.y_desc.as_str())
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .draw()?;
    if all.is_empty() {
        return no_data(area, "no data sets");
    }
    for se in &s.series {
        let c = se.colour;
        chart
            .draw_series(
                se.points
                    .iter()
                    .copied()
                    .filter(finite)
                    .map(move |p| Circle::new(p, 4, data_style(c))),
            )?
            .label(se.label.as_str())
            .legend(move |(x, y)| Circle::new((x + 8, y), 4, c.filled()));
    }
    if s.series.len() > 1 {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FONT, 14))
            .draw()?;
    }
    Ok(())
}

impl Figure for Scatter {
    fn size(&self) -> (u32, u32) {
        self.size
    }
    fn name(&self) -> String {
        format!("scatter plot `{}`", self.title)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw_scatter(root, self)
    }
}

/// Several scatter plots in a grid of `cols` columns.
pub struct ScatterGrid {
    /// The plots, row by row.
    pub plots: Vec<Scatter>,
    /// Columns.
    pub cols: usize,
    /// Size of one cell.
    pub cell: (u32, u32),
}

impl Figure for ScatterGrid {
    fn size(&self) -> (u32, u32) {
        let cols = self.cols.max(1);
        let rows = self.plots.len().div_ceil(cols).max(1);
        (self.cell.0 * cols as u32, self.cell.1 * rows as u32)
    }
    fn name(&self) -> String {
        "scatter plots of Figs. 12-14".into()
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let cols = self.cols.max(1);
        let rows = self.plots.len().div_ceil(cols).max(1);
        let areas = root.split_evenly((rows, cols));
        for (a, p) in areas.iter().zip(&self.plots) {
            draw_scatter(a, p)?;
        }
        Ok(())
    }
}

/// Colour of the first and second series of a scatter plot.
const SERIES_A: RGBColor = RGBColor(31, 119, 180);
const SERIES_B: RGBColor = RGBColor(214, 39, 40);

/// The scatter plots of Figs. 12–14 from the data-set points: (file stem,
/// plot).
pub fn paper_scatters(points: &[DataSetPoint]) -> Vec<(&'static str, Scatter)> {
    let one = |title: &str, xd: &str, yd: &str, f: &dyn Fn(&DataSetPoint) -> (f64, f64)| Scatter {
        title: title.into(),
        x_desc: xd.into(),
        y_desc: yd.into(),
        series: vec![Series {
            label: yd.into(),
            colour: SERIES_A,
            points: points.iter().map(f).collect(),
        }],
        size: (520, 400),
    };
    let mut odb = one(
        "Fig. 14(a): O.D.B. and correctness vs S(I)",
        "S(I)",
        "percent",
        &|p| (p.s_in, p.odb),
    );
    odb.series[0].label = "O.D.B. %".into();
    odb.series.push(Series {
        label: "Correctness %".into(),
        colour: SERIES_B,
        points: points.iter().map(|p| (p.s_in, p.correctness)).collect(),
    });
    vec![
        (
            "fig12a-smoothness",
            one("Fig. 12(a): S(O) vs S(I)", "S(I)", "S(O)", &|p| {
                (p.s_in, p.s_out)
            }),
        ),
        (
            "fig12b-error",
            one("Fig. 12(b): E(A) vs S(I)", "S(I)", "E(A)", &|p| {
                (p.s_in, p.e)
            }),
        ),
        (
            "fig13a-aspects",
            one("Fig. 13(a): # aspects vs S(I)", "S(I)", "# aspects", &|p| {
                (p.s_in, p.aspects)
            }),
        ),
        (
            "fig13b-demerit",
            one("Fig. 13(b): η(O) vs η(I)", "η(I)", "η(O)", &|p| {
                (p.eta_in, p.eta_out)
            }),
        ),
        ("fig14a-odb-correctness", odb),
        (
            "fig14b-error-reduction",
            one(
                "Fig. 14(b): error reduction vs S(I)",
                "S(I)",
                "Err. redn. %",
                &|p| (p.s_in, p.err_redn),
            ),
        ),
    ]
}

/// Fig. 16: the spherical array, raw data above and AAG output below, one
/// cell per site at its (row, column), coloured by class.
pub struct SphereArray<'a> {
    /// Object name (for the title).
    pub name: &'a str,
    /// The sphere.
    pub sphere: &'a SphereView,
}

impl SphereArray<'_> {
    fn grid(&self) -> (usize, usize) {
        let rows = self
            .sphere
            .layout
            .iter()
            .map(|p| p.0 + 1)
            .max()
            .unwrap_or(1);
        let cols = self
            .sphere
            .layout
            .iter()
            .map(|p| p.1 + 1)
            .max()
            .unwrap_or(1);
        (rows, cols)
    }
    fn cell(&self) -> u32 {
        let (rows, cols) = self.grid();
        let by_w = 960 / cols.max(1) as u32;
        let by_h = 360 / rows.max(1) as u32;
        by_w.min(by_h).clamp(2, 18)
    }
    fn panel(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        let c = self.cell();
        ((cols as u32 * c + 40).max(360), rows as u32 * c + 44)
    }
}

impl Figure for SphereArray<'_> {
    fn size(&self) -> (u32, u32) {
        let (w, h) = self.panel();
        (w, 2 * h)
    }
    fn name(&self) -> String {
        format!("spherical array of {}", self.name)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        root.fill(&WHITE)?;
        let (w, h) = self.panel();
        let c = self.cell() as i32;
        let s = self.sphere;
        let panels: [(String, Vec<Option<usize>>); 2] = [
            (
                format!(
                    "{}: raw aspect data (spherical array, Q = {})",
                    self.name, s.q
                ),
                s.raw.clone(),
            ),
            (
                format!("{}: AAG output", self.name),
                s.cleaned.iter().map(|&x| Some(x)).collect(),
            ),
        ];
        for (k, (title, labels)) in panels.iter().enumerate() {
            let oy = k as i32 * h as i32;
            root.draw_text(
                title,
                &font(15.0).pos(Pos::new(HPos::Center, VPos::Top)),
                (w as i32 / 2, oy + 8),
            )?;
            for (site, l) in labels.iter().enumerate() {
                let Some(&(r, col)) = s.layout.get(site) else {
                    continue;
                };
                let x0 = 20 + col as i32 * c;
                let y0 = oy + 34 + r as i32 * c;
                let rect = [(x0, y0), (x0 + c, y0 + c)];
                match l {
                    Some(cl) => root.draw(&Rectangle::new(rect, data_style(class_colour(*cl))))?,
                    None => root.draw(&Rectangle::new(rect, MISSING.filled()))?,
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_of_a_linear_sequence() {
        // 1 1 2 2 2 1 → three runs; the ends are not joined (the plot is
        // the flattened circle).
        let r = runs(&[1, 1, 2, 2, 2, 1]);
        assert_eq!(r, vec![(0, 2, 1), (2, 3, 2), (5, 1, 1)]);
        assert!(runs::<u8>(&[]).is_empty());
    }

    #[test]
    fn heat_colour_ends() {
        assert_eq!(heat_colour(0.0), RGBColor(247, 251, 255));
        assert_eq!(heat_colour(1.0), RGBColor(8, 48, 107));
        assert_eq!(heat_colour(7.0), heat_colour(1.0));
    }

    #[test]
    fn padded_range_handles_degenerate_input() {
        assert_eq!(padded_range([].into_iter()), 0.0..1.0);
        let r = padded_range([5.0, 5.0, f64::NAN].into_iter());
        assert!(r.start < 5.0 && r.end > 5.0);
    }
}

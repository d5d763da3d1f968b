//! A small 2D drawing: world-coordinate primitives rendered to SVG (text) or PNG
//! (`tiny-skia` rasteriser), and the scene pictures `cfree plan` and `cfree demo` share (the
//! workspace and obstacles from above, the robot's outline, writing SVG/PNG files and the
//! HTML viewer page of `cfree::scene::view_html`).
//! Cost: O(number of primitives); a 600 px PNG of 10k points takes a few milliseconds.

use crate::CliError;
use cfree::scene::{footprint, Placement, Scene};
use std::fmt::Write as _;

/// An RGBA colour.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Color(pub u8, pub u8, pub u8, pub u8);

impl Color {
    pub const BLACK: Color = Color(0, 0, 0, 255);
    pub const RED: Color = Color(200, 30, 30, 255);
    pub const BLUE: Color = Color(120, 160, 220, 255);

    fn svg(&self) -> String {
        format!("rgb({},{},{})", self.0, self.1, self.2)
    }

    fn opacity(&self) -> f64 {
        self.3 as f64 / 255.0
    }
}

/// Stroke or fill of a primitive.
#[derive(Debug, Clone, Copy)]
pub struct Style {
    pub fill: Option<Color>,
    pub stroke: Option<Color>,
    /// Stroke width in pixels.
    pub width: f64,
}

impl Style {
    pub fn fill(c: Color) -> Self {
        Style { fill: Some(c), stroke: None, width: 0.0 }
    }

    pub fn stroke(c: Color, width: f64) -> Self {
        Style { fill: None, stroke: Some(c), width }
    }
}

#[derive(Debug, Clone)]
enum Item {
    Line([f64; 2], [f64; 2], Style),
    Circle([f64; 2], f64, Style),
    /// A circle whose radius is in pixels (a marker), not world units.
    Dot([f64; 2], f64, Style),
    Polygon(Vec<[f64; 2]>, Style),
    Text([f64; 2], String),
}

/// A picture of the world box `[lo, hi]`, `width` pixels wide (height follows the aspect).
#[derive(Debug, Clone)]
pub struct Drawing {
    lo: [f64; 2],
    hi: [f64; 2],
    width: u32,
    height: u32,
    margin: f64,
    items: Vec<Item>,
}

impl Drawing {
    pub fn new(lo: [f64; 2], hi: [f64; 2], width: u32) -> Self {
        let (w, h) = ((hi[0] - lo[0]).max(1e-12), (hi[1] - lo[1]).max(1e-12));
        let height = ((width as f64) * h / w).round().clamp(50.0, 4.0 * width as f64) as u32;
        Drawing { lo, hi, width, height, margin: 20.0, items: vec![] }
    }

    fn scale(&self) -> f64 {
        let (w, h) = ((self.hi[0] - self.lo[0]).max(1e-12), (self.hi[1] - self.lo[1]).max(1e-12));
        f64::min((self.width as f64 - 2.0 * self.margin) / w, (self.height as f64 - 2.0 * self.margin) / h)
    }

    /// World point to pixel (y up in the world, down on the picture).
    fn px(&self, p: [f64; 2]) -> (f64, f64) {
        let s = self.scale();
        (self.margin + (p[0] - self.lo[0]) * s, self.height as f64 - self.margin - (p[1] - self.lo[1]) * s)
    }

    pub fn line(&mut self, a: [f64; 2], b: [f64; 2], style: Style) {
        self.items.push(Item::Line(a, b, style));
    }

    pub fn circle(&mut self, c: [f64; 2], r: f64, style: Style) {
        self.items.push(Item::Circle(c, r, style));
    }

    pub fn dot(&mut self, c: [f64; 2], radius_px: f64, style: Style) {
        self.items.push(Item::Dot(c, radius_px, style));
    }

    pub fn polygon(&mut self, pts: Vec<[f64; 2]>, style: Style) {
        self.items.push(Item::Polygon(pts, style));
    }

    pub fn rect(&mut self, lo: [f64; 2], hi: [f64; 2], style: Style) {
        self.polygon(vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]], style);
    }

    /// A caption in the top-left corner (SVG only; the PNG has no font).
    pub fn text(&mut self, at: [f64; 2], s: impl Into<String>) {
        self.items.push(Item::Text(at, s.into()));
    }

    fn svg_style(st: &Style) -> String {
        let fill = match st.fill {
            Some(c) => format!("fill=\"{}\" fill-opacity=\"{:.3}\"", c.svg(), c.opacity()),
            None => "fill=\"none\"".into(),
        };
        let stroke = match st.stroke {
            Some(c) => format!(
                " stroke=\"{}\" stroke-opacity=\"{:.3}\" stroke-width=\"{}\"",
                c.svg(),
                c.opacity(),
                st.width
            ),
            None => String::new(),
        };
        fill + &stroke
    }

    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">",
            self.width, self.height, self.width, self.height
        );
        let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
        let scale = self.scale();
        for it in &self.items {
            match it {
                Item::Line(a, b, st) => {
                    let ((x0, y0), (x1, y1)) = (self.px(*a), self.px(*b));
                    let _ = writeln!(
                        s,
                        "<line x1=\"{x0:.2}\" y1=\"{y0:.2}\" x2=\"{x1:.2}\" y2=\"{y1:.2}\" {}/>",
                        Self::svg_style(st)
                    );
                }
                Item::Circle(c, r, st) => {
                    let (x, y) = self.px(*c);
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{:.2}\" {}/>",
                        r * scale,
                        Self::svg_style(st)
                    );
                }
                Item::Dot(c, r, st) => {
                    let (x, y) = self.px(*c);
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{r:.2}\" {}/>",
                        Self::svg_style(st)
                    );
                }
                Item::Polygon(pts, st) => {
                    let p: Vec<String> = pts
                        .iter()
                        .map(|q| {
                            let (x, y) = self.px(*q);
                            format!("{x:.2},{y:.2}")
                        })
                        .collect();
                    let _ = writeln!(s, "<polygon points=\"{}\" {}/>", p.join(" "), Self::svg_style(st));
                }
                Item::Text(at, t) => {
                    let (x, y) = self.px(*at);
                    let esc = t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
                    let _ = writeln!(s, "<text x=\"{x:.2}\" y=\"{y:.2}\" font-family=\"sans-serif\" font-size=\"13\">{esc}</text>");
                }
            }
        }
        s.push_str("</svg>\n");
        s
    }

    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Stroke, Transform};
        let mut pm = Pixmap::new(self.width, self.height).ok_or("picture size is zero")?;
        pm.fill(tiny_skia::Color::WHITE);
        let paint = |c: Color| {
            let mut p = Paint::default();
            p.set_color_rgba8(c.0, c.1, c.2, c.3);
            p.anti_alias = true;
            p
        };
        let scale = self.scale();
        let draw = |pm: &mut Pixmap, path: Option<tiny_skia::Path>, st: &Style| {
            let Some(path) = path else { return };
            if let Some(c) = st.fill {
                pm.fill_path(&path, &paint(c), FillRule::Winding, Transform::identity(), None);
            }
            if let Some(c) = st.stroke {
                let stroke = Stroke { width: st.width as f32, ..Stroke::default() };
                pm.stroke_path(&path, &paint(c), &stroke, Transform::identity(), None);
            }
        };
        for it in &self.items {
            match it {
                Item::Line(a, b, st) => {
                    let ((x0, y0), (x1, y1)) = (self.px(*a), self.px(*b));
                    let mut pb = PathBuilder::new();
                    pb.move_to(x0 as f32, y0 as f32);
                    pb.line_to(x1 as f32, y1 as f32);
                    draw(&mut pm, pb.finish(), st);
                }
                Item::Circle(c, r, st) => {
                    let (x, y) = self.px(*c);
                    draw(
                        &mut pm,
                        PathBuilder::from_circle(x as f32, y as f32, (r * scale).max(0.1) as f32),
                        st,
                    );
                }
                Item::Dot(c, r, st) => {
                    let (x, y) = self.px(*c);
                    draw(&mut pm, PathBuilder::from_circle(x as f32, y as f32, *r as f32), st);
                }
                Item::Polygon(pts, st) => {
                    let mut pb = PathBuilder::new();
                    for (i, q) in pts.iter().enumerate() {
                        let (x, y) = self.px(*q);
                        if i == 0 {
                            pb.move_to(x as f32, y as f32);
                        } else {
                            pb.line_to(x as f32, y as f32);
                        }
                    }
                    pb.close();
                    draw(&mut pm, pb.finish(), st);
                }
                Item::Text(..) => {}
            }
        }
        pm.encode_png().map_err(|e| e.to_string())
    }
}

// ───────────────────────────── scene pictures ─────────────────────────────

/// Checks, before any work, that each output file can be written: opened for writing
/// (created when missing, its contents kept until the real write). A bad path is an error
/// naming the flag, at once rather than after the runs.
pub fn check_outputs(outputs: &[(&str, Option<&str>)]) -> Result<(), CliError> {
    for &(flag, path) in outputs {
        if let Some(path) = path {
            std::fs::OpenOptions::new()
                .write(true)
                .create(true)
                .truncate(false)
                .open(path)
                .map_err(|e| CliError(format!("{flag}: cannot write '{path}': {e}")))?;
        }
    }
    Ok(())
}

pub fn write_pictures(d: &Drawing, svg: Option<&str>, png: Option<&str>) -> Result<(), CliError> {
    if let Some(path) = svg {
        std::fs::write(path, d.to_svg())
            .map_err(|e| CliError(format!("--svg: cannot write '{path}': {e}")))?;
    }
    if let Some(path) = png {
        let bytes = d.to_png().map_err(|e| CliError(format!("--png: {e}")))?;
        std::fs::write(path, bytes).map_err(|e| CliError(format!("--png: cannot write '{path}': {e}")))?;
    }
    Ok(())
}

/// Writes the viewer page of `view` to `path` (the `--html` output).
pub fn write_html(scene: &Scene, view: &cfree::scene::ViewPath, path: &str) -> Result<(), CliError> {
    let page = cfree::scene::view_html(scene, view).map_err(|e| CliError(format!("--html: {e}")))?;
    std::fs::write(path, page).map_err(|e| CliError(format!("--html: cannot write '{path}': {e}")))
}

/// The canvas over [lo, hi] with the workspace box and the obstacles from above.
pub fn scene_background(scene: &Scene, lo: [f64; 2], hi: [f64; 2]) -> Drawing {
    let pad = 0.02 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let mut d = Drawing::new([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad], 800);
    d.rect(
        lo,
        hi,
        Style { fill: Some(Color(250, 250, 250, 255)), stroke: Some(Color(120, 120, 120, 255)), width: 1.0 },
    );
    for fp in scene.world.footprints() {
        let fp: Vec<[f64; 2]> = fp
            .into_iter()
            .map(|p| [p[0].clamp(lo[0] - pad, hi[0] + pad), p[1].clamp(lo[1] - pad, hi[1] + pad)])
            .collect();
        d.polygon(fp, Style::fill(Color(90, 90, 100, 255)));
    }
    d
}

/// The robot's outline from above at configuration `q`.
pub fn robot_outline(d: &mut Drawing, scene: &Scene, q: &[f64], style: Style) {
    let Ok(pose) = scene.pose(q) else { return };
    if let Placement::Point(_) = scene.placement {
        if scene.robot.parts.len() == 1
            && matches!(scene.robot.parts[0].0, cfree::collide::Shape::Sphere { radius } if radius == 0.0)
        {
            d.dot([q[0], q[1]], 4.0, style);
            return;
        }
    }
    for (shape, local) in &scene.robot.parts {
        d.polygon(footprint(shape, &pose.mul(local)), style);
    }
}

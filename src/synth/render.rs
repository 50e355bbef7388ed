//! Shading: a key light with cast shadows (a shadow map), a fill light,
//! ambient light, Lambert and Blinn–Phong specular terms, a ground plane
//! (the turntable top) and a studio backdrop; supersampled anti-aliasing.

use image::RgbImage;

use super::camera::{Projector, TurntableCamera};
use super::mesh::{Material, Vec3};
use super::raster::{Buffers, NONE};
use super::Model;

/// Side of the (square) shadow map, texels.
const SHADOW_MAP_SIZE: usize = 384;
/// Constant depth bias of the shadow test, in shadow-map texels.
const SHADOW_BIAS_TEXELS: f64 = 1.5;
/// Slope-scaled depth bias, texels per unit of tan(angle between surface
/// normal and light): a surface lit at a grazing angle changes depth by
/// tan(angle) texels per texel of the map, so a constant bias alone leaves
/// "shadow acne" (stripes of false self-shadow that the detectors see as
/// lines).
const SHADOW_SLOPE_BIAS: f64 = 1.5;
/// Fraction of the key light a cast shadow blocks: the studio is a light
/// tent (a large diffuse key), so shadows are soft and faint rather than
/// black; hard shadows gave strong straight shadow edges and shadow
/// regions on the turntable that no ground truth (and no paper rig with a
/// diffuse key) has, a systematic error no aspect-graph smoothing undoes.
const SHADOW_OPACITY: f32 = 0.15;
/// Scale of every material's specular strength: the models are painted
/// nearly matte. Glossy highlights on the tessellated cylinders and
/// ellipsoids drew long straight highlight bands that the line detector
/// counts and no geometric truth has.
const SPECULAR_SCALE: f32 = 0.3;
/// Cap of tan(angle) in the slope-scaled bias (beyond ~84° the surface is
/// barely lit anyway).
const SHADOW_MAX_SLOPE: f64 = 10.0;
/// Half-side of the ground plane, in bounding-sphere radii.
const GROUND_EXTENT: f64 = 8.0;
/// Key light: azimuth from the camera direction (positive = camera's left)
/// and elevation, degrees; intensity.
const KEY_AZIMUTH_DEG: f64 = 35.0;
const KEY_ELEVATION_DEG: f64 = 55.0;
const KEY_INTENSITY: f32 = 0.95;
/// Fill light (no shadows): from the camera's right, low.
const FILL_AZIMUTH_DEG: f64 = -60.0;
const FILL_ELEVATION_DEG: f64 = 20.0;
const FILL_INTENSITY: f32 = 0.30;
/// Ambient (sky) light.
const AMBIENT: f32 = 0.18;
/// Albedo of the turntable cloth.
const GROUND_ALBEDO: [f32; 3] = [0.62, 0.62, 0.60];
/// Backdrop colour at the top and bottom of the frame (linear).
const BACKDROP_TOP: [f32; 3] = [0.30, 0.33, 0.38];
const BACKDROP_BOTTOM: [f32; 3] = [0.45, 0.47, 0.50];

/// The lights of one frame (directions towards the light, turntable frame).
#[derive(Debug, Clone, Copy)]
pub struct Lighting {
    /// Towards the key light.
    pub key_dir: Vec3,
    /// Key light intensity.
    pub key: f32,
    /// Towards the fill light.
    pub fill_dir: Vec3,
    /// Fill light intensity.
    pub fill: f32,
}

fn direction(azimuth_deg: f64, elevation_deg: f64) -> Vec3 {
    // Azimuth 0 = towards the camera (−y); positive turns to the camera's
    // left (−x).
    let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
    Vec3::new(-a.sin() * e.cos(), -a.cos() * e.cos(), e.sin())
}

impl Lighting {
    /// The studio lights, with the key light turned by the given jitter
    /// (degrees) and scaled by `key_gain`.
    pub fn studio(d_azimuth: f64, d_elevation: f64, key_gain: f64) -> Self {
        Lighting {
            key_dir: direction(
                KEY_AZIMUTH_DEG + d_azimuth,
                (KEY_ELEVATION_DEG + d_elevation).clamp(5.0, 89.0),
            ),
            key: KEY_INTENSITY * key_gain.max(0.0) as f32,
            fill_dir: direction(FILL_AZIMUTH_DEG, FILL_ELEVATION_DEG),
            fill: FILL_INTENSITY,
        }
    }
}

/// Image sample → shadow map.
enum ToMap<'a> {
    /// Rows of an affine map (orthographic camera).
    Affine([[f32; 4]; 3]),
    /// Unproject through the view, then project into the map.
    Exact(&'a Projector),
}

struct ShadowMap {
    buf: Buffers,
    /// `buf.depth` inside a border of one texel of +∞ on every side
    /// ((N + 2)² texels, row-major), so that [`ShadowMap::light`] reads the
    /// four texels of a 2×2 block on or beside the map without a bounds
    /// test per texel (a texel off the map is lit, and +∞ is lit for every
    /// depth but NaN, which takes the plain path).
    padded: Vec<f32>,
    u: Vec3,
    v: Vec3,
    w: Vec3,
    half: f64,
    texel: f32,
}

impl ShadowMap {
    fn build(model: &Model, turned: &[Vec3], light: Vec3) -> Self {
        let w = light.normalize();
        let u = Vec3::z().cross(&w);
        let u = if u.norm() < 1e-6 {
            Vec3::x()
        } else {
            u.normalize()
        };
        let v = w.cross(&u);
        let half = model.radius * 1.05;
        let n = SHADOW_MAP_SIZE;
        let texel = 2.0 * half / n as f64;
        let mut sm = ShadowMap {
            buf: Buffers::depth_only(n, n),
            padded: Vec::new(),
            u,
            v,
            w,
            half,
            texel: texel as f32,
        };
        let pts: Vec<[f32; 3]> = turned.iter().map(|q| sm.to_map(q)).collect();
        for tri in &model.mesh.triangles {
            let p = tri.v.map(|i| pts[i as usize]);
            sm.buf.draw(p, 0);
        }
        let mut padded = vec![f32::INFINITY; (n + 2) * (n + 2)];
        for (dst, src) in padded
            .chunks_exact_mut(n + 2)
            .skip(1)
            .zip(sm.buf.depth.chunks_exact(n))
        {
            dst[1..=n].copy_from_slice(src);
        }
        sm.padded = padded;
        sm
    }

    fn to_map(&self, q: &Vec3) -> [f32; 3] {
        let n = SHADOW_MAP_SIZE as f64;
        [
            ((q.dot(&self.u) + self.half) / (2.0 * self.half) * n) as f32,
            ((self.half - q.dot(&self.v)) / (2.0 * self.half) * n) as f32,
            (-q.dot(&self.w)) as f32,
        ]
    }

    /// The map from image sample (x, y, depth) to shadow-map (x, y,
    /// depth): affine for the orthographic camera (unprojection and light
    /// projection are both affine), exact per sample for the perspective
    /// camera.
    fn map_from<'a>(&self, proj: &'a Projector) -> ToMap<'a> {
        if proj.is_perspective() {
            return ToMap::Exact(proj);
        }
        let o = self.to_map(&proj.unproject(0.0, 0.0, 0.0));
        let ex = self.to_map(&proj.unproject(1.0, 0.0, 0.0));
        let ey = self.to_map(&proj.unproject(0.0, 1.0, 0.0));
        let ed = self.to_map(&proj.unproject(0.0, 0.0, 1.0));
        ToMap::Affine([0, 1, 2].map(|k| [ex[k] - o[k], ey[k] - o[k], ed[k] - o[k], o[k]]))
    }

    /// The depth bias of the shadow test on a surface whose normal makes
    /// cosine `cos_light` with the light direction (constant plus
    /// slope-scaled, in map depth units).
    fn bias(&self, cos_light: f32) -> f32 {
        let c = (cos_light as f64).clamp(1e-3, 1.0);
        let tan = ((1.0 - c * c).sqrt() / c).min(SHADOW_MAX_SLOPE);
        self.texel * (SHADOW_BIAS_TEXELS + SHADOW_SLOPE_BIAS * tan) as f32
    }

    /// Fraction of the key light reaching the image sample at (x, y,
    /// depth), through the map `m` (2×2 percentage-closer filtering), with
    /// the depth bias `bias` ([`ShadowMap::bias`] of the surface).
    #[inline(always)]
    fn light(&self, m: &ToMap, x: f32, y: f32, depth: f32, bias: f32) -> f32 {
        let [x, y, d] = match m {
            ToMap::Affine(m) => {
                let at = |r: &[f32; 4]| r[0] * x + r[1] * y + r[2] * depth + r[3];
                [at(&m[0]), at(&m[1]), at(&m[2])]
            }
            ToMap::Exact(proj) => self.to_map(&proj.unproject(x as f64, y as f64, depth as f64)),
        };
        // Shifted by a positive offset so that truncation is floor (no libm
        // call in the hot loop).
        const OFF: f32 = 4096.0;
        const N: i32 = SHADOW_MAP_SIZE as i32;
        let (fx, fy) = (x - 0.5 + OFF, y - 0.5 + OFF);
        // Every texel outside the map is lit, and the blend of four lit
        // texels is exactly 1 ((1 − t) + t = 1 in f32 for every t in
        // [0, 1]: checked exhaustively), so a sample whose 2×2 block lies
        // wholly off the map (or a NaN) is lit without the blend.
        if !(fx >= OFF - 1.0 && fy >= OFF - 1.0 && fx < OFF + N as f32 && fy < OFF + N as f32) {
            return 1.0;
        }
        let (ix, iy) = (fx as i32, fy as i32);
        let (tx, ty) = (fx - ix as f32, fy - iy as f32);
        let (ix, iy) = (ix - OFF as i32, iy - OFF as i32);
        let db = d - bias;
        if !db.is_nan() {
            // The block's texels (ix, iy) … (ix + 1, iy + 1) in the padded
            // map: −1 ≤ ix, iy ≤ N − 1 by the test above.
            const P: usize = SHADOW_MAP_SIZE + 2;
            let base = (iy + 1) as usize * P + (ix + 1) as usize;
            let z = &self.padded[base..base + P + 2];
            let lit = |z: f32| if db <= z { 1.0f32 } else { 0.0 };
            let (l00, l10, l01, l11) = (lit(z[0]), lit(z[1]), lit(z[P]), lit(z[P + 1]));
            if l00 + l10 + l01 + l11 == 4.0 {
                return 1.0;
            }
            let top = l00 * (1.0 - tx) + l10 * tx;
            let bot = l01 * (1.0 - tx) + l11 * tx;
            return 1.0 - SHADOW_OPACITY * (1.0 - (top * (1.0 - ty) + bot * ty));
        }
        let lit = |i: i32, j: i32| -> f32 {
            if i < 0 || j < 0 || i >= N || j >= N {
                return 1.0;
            }
            let z = self.buf.depth[(j * N + i) as usize];
            if db <= z {
                1.0
            } else {
                0.0
            }
        };
        let (l00, l10, l01, l11) = (
            lit(ix, iy),
            lit(ix + 1, iy),
            lit(ix, iy + 1),
            lit(ix + 1, iy + 1),
        );
        if l00 + l10 + l01 + l11 == 4.0 {
            return 1.0;
        }
        let top = l00 * (1.0 - tx) + l10 * tx;
        let bot = l01 * (1.0 - tx) + l11 * tx;
        1.0 - SHADOW_OPACITY * (1.0 - (top * (1.0 - ty) + bot * ty))
    }
}

/// Linear [0, 1] → 8-bit with a display gamma of 2.2, by table.
struct Gamma([u8; 4097]);

impl Gamma {
    /// The one table (built once per process: 4 097 `powf` calls were a
    /// visible part of every view).
    fn get() -> &'static Self {
        static TABLE: std::sync::OnceLock<Gamma> = std::sync::OnceLock::new();
        TABLE.get_or_init(Gamma::new)
    }
    fn new() -> Self {
        let mut t = [0u8; 4097];
        for (i, v) in t.iter_mut().enumerate() {
            *v = ((i as f32 / 4096.0).powf(1.0 / 2.2) * 255.0).round() as u8;
        }
        Gamma(t)
    }
    /// [`Gamma::apply`] of each channel.
    #[inline(always)]
    fn encode(&self, c: [f32; 3]) -> [u8; 3] {
        [self.apply(c[0]), self.apply(c[1]), self.apply(c[2])]
    }
    #[inline(always)]
    fn apply(&self, x: f32) -> u8 {
        // In [0, 4096] (or NaN, which casts to 0 either way): an i32
        // conversion truncates as the saturating usize one does, in fewer
        // instructions.
        self.0[(x.clamp(0.0, 1.0) * 4096.0) as i32 as usize]
    }
}

/// Rec. 709 luma weights of the `image` crate's grey conversion
/// (`to_luma8`), which the detectors see.
pub(crate) const LUMA: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// The grey level (0–255, after the display gamma and the detectors'
/// grey conversion) of an unshadowed surface of material `m` with unit
/// normal `n` (camera-fixed frame, as `Projector::turn_vector` gives it)
/// under `light`, seen from direction `view`: the renderer's own shading
/// model evaluated at one normal. The ground truth uses it to decide which
/// edges and regions have contrast (geometry and lighting, never pixels).
pub fn surface_grey(m: &Material, n: &Vec3, light: &Lighting, view: &Vec3) -> f32 {
    luma_of_linear(surface_linear(m, n, light, view))
}

/// The linear RGB of an unshadowed surface ([`surface_grey`] before the
/// display gamma and the grey conversion).
fn surface_linear(m: &Material, n: &Vec3, light: &Lighting, view: &Vec3) -> [f32; 3] {
    let key_dir = light.key_dir.normalize();
    let fill_dir = light.fill_dir.normalize();
    let half_vec = (key_dir + *view).normalize();
    let diff = AMBIENT * (0.6 + 0.4 * n.z.max(0.0) as f32)
        + light.key * n.dot(&key_dir).max(0.0) as f32
        + light.fill * n.dot(&fill_dir).max(0.0) as f32;
    let spec = if n.dot(&key_dir) > 0.0 && m.specular > 0.0 {
        light.key
            * SPECULAR_SCALE
            * m.specular
            * (n.dot(&half_vec).max(0.0) as f32).powf(m.shininess)
    } else {
        0.0
    };
    m.albedo.map(|a| a * diff + spec)
}

/// The display-encoded colour (0–255 per channel, after the display
/// gamma) of an unshadowed surface, as [`surface_grey`] takes it: the
/// ground truth's colour contrast rule compares these channel by channel.
pub fn surface_colour(m: &Material, n: &Vec3, light: &Lighting, view: &Vec3) -> [f32; 3] {
    encode_linear(surface_linear(m, n, light, view))
}

/// The display-encoded colour of the unshadowed turntable top under `light`.
pub fn ground_colour(light: &Lighting) -> [f32; 3] {
    let e = AMBIENT
        + light.key_dir.normalize().z.max(0.0) as f32 * light.key
        + light.fill_dir.normalize().z.max(0.0) as f32 * light.fill;
    encode_linear(GROUND_ALBEDO.map(|a| a * e))
}

fn encode_linear(c: [f32; 3]) -> [f32; 3] {
    c.map(|v| v.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0)
}

/// The grey level of the unshadowed turntable top under `light` (what
/// surrounds most silhouettes).
pub fn ground_grey(light: &Lighting) -> f32 {
    let e = AMBIENT
        + light.key_dir.normalize().z.max(0.0) as f32 * light.key
        + light.fill_dir.normalize().z.max(0.0) as f32 * light.fill;
    luma_of_linear(GROUND_ALBEDO.map(|a| a * e))
}

fn luma_of_linear(c: [f32; 3]) -> f32 {
    (0..3)
        .map(|k| LUMA[k] * c[k].clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0)
        .sum()
}

/// Renders one noise-free view at turntable angle `theta` (radians).
pub fn shade_view(model: &Model, cam: &TurntableCamera, theta: f64, light: &Lighting) -> RgbImage {
    let scene = Scene::new(model, cam, theta, light);
    let buf = scene.rasterize();
    scene.resolve(&buf, cam.width, cam.height)
}

/// One triangle's screen-space setup of its barycentric weights: the
/// corner differences [`Scene::shade_object`] needs, computed once per
/// triangle instead of once per sample (the same `f32` values).
#[derive(Debug, Clone, Copy)]
struct TriSetup {
    /// Corner a (x, y).
    a: [f32; 2],
    /// b − a.
    ba: [f32; 2],
    /// c − a.
    ca: [f32; 2],
    /// Twice the signed area.
    area: f32,
}

/// Everything the shading of one view reads, computed once per view.
struct Scene<'a> {
    model: &'a Model,
    light: &'a Lighting,
    proj: Projector,
    /// Supersampling factor and the sample grid's size.
    ss: usize,
    w: usize,
    h: usize,
    turned: Vec<Vec3>,
    screen: Vec<[f32; 3]>,
    tris: Vec<TriSetup>,
    shadow: ShadowMap,
    key_dir: Vec3,
    fill_dir: Vec3,
    half_vec: Vec3,
    ground_key: f32,
    ground_fill: f32,
    /// The shadow bias of the ground and of each triangle (from its
    /// geometric normal: a shading normal may lean towards the light on a
    /// face that is lit at a grazing angle).
    ground_bias: f32,
    tri_bias: Vec<f32>,
    /// Backdrop colour per sample row.
    backdrop: Vec<[f32; 3]>,
    /// Height of the ground plane (turntable frame) and its half-side.
    zg: f64,
    g: f64,
}

/// The ground seen by the pixel centres of an orthographic view: its depth
/// per pixel row (`None` where the row misses the ground) and whether each
/// pixel column lies on it. The orthographic ground depth depends on y
/// only and the ground's extent test splits into an x and a y part, so the
/// per-pixel values are exactly [`Scene::ground_depth`]'s.
struct GroundRows {
    depth: Vec<Option<f32>>,
    column: Vec<bool>,
}

impl<'a> Scene<'a> {
    fn new(model: &'a Model, cam: &TurntableCamera, theta: f64, light: &'a Lighting) -> Self {
        let ss = cam.supersample.max(1);
        let proj = Projector::new(cam, theta, model.centre, model.radius, ss);
        let (w, h) = ((cam.width * ss) as usize, (cam.height * ss) as usize);
        let mesh = &model.mesh;
        let turned: Vec<Vec3> = mesh.vertices.iter().map(|v| proj.turn(v)).collect();
        let screen: Vec<[f32; 3]> = turned
            .iter()
            .map(|q| proj.project(q).map(|x| x as f32))
            .collect();
        let tris = mesh
            .triangles
            .iter()
            .map(|tri| {
                let [a, b, c] = tri.v.map(|i| screen[i as usize]);
                TriSetup {
                    a: [a[0], a[1]],
                    ba: [b[0] - a[0], b[1] - a[1]],
                    ca: [c[0] - a[0], c[1] - a[1]],
                    area: (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]),
                }
            })
            .collect();
        let shadow = ShadowMap::build(model, &turned, light.key_dir);
        let key_dir = light.key_dir.normalize();
        let fill_dir = light.fill_dir.normalize();
        let backdrop = (0..h)
            .map(|y| {
                let t = y as f32 / h as f32;
                [0, 1, 2].map(|k| BACKDROP_TOP[k] * (1.0 - t) + BACKDROP_BOTTOM[k] * t)
            })
            .collect();
        let tri_bias = model
            .face_normals
            .iter()
            .map(|n| shadow.bias(proj.turn_vector(n).normalize().dot(&key_dir) as f32))
            .collect();
        Scene {
            model,
            light,
            ss: ss as usize,
            w,
            h,
            turned,
            screen,
            tris,
            key_dir,
            fill_dir,
            half_vec: (key_dir + proj.toward_camera()).normalize(),
            ground_key: key_dir.z.max(0.0) as f32 * light.key,
            ground_fill: fill_dir.z.max(0.0) as f32 * light.fill,
            ground_bias: shadow.bias(key_dir.z as f32),
            tri_bias,
            backdrop,
            shadow,
            zg: model.min_z - model.centre.z,
            g: GROUND_EXTENT * model.radius,
            proj,
        }
    }

    /// The z-buffer of the front-facing triangles. The ground plane (the
    /// turntable top, z = lowest point) is not rasterized: where no
    /// triangle is drawn, its depth follows from the plane equation, and it
    /// never hides the object standing on it.
    fn rasterize(&self) -> Buffers {
        let mut buf = Buffers::new(self.w, self.h);
        let proj = &self.proj;
        for (t, tri) in self.model.mesh.triangles.iter().enumerate() {
            let at = proj.view_from(&self.turned[tri.v[0] as usize]);
            if proj.turn_vector(&self.model.face_normals[t]).dot(&at) <= 0.0 {
                continue;
            }
            buf.draw(tri.v.map(|i| self.screen[i as usize]), t as u32);
        }
        buf
    }

    /// Depth of the ground plane at sample (x, y), or `None` off it.
    fn ground_depth(&self, x: f64, y: f64) -> Option<f32> {
        let d = self.proj.ground_depth(x, y, self.zg)?;
        let q = self.proj.unproject(x, y, d);
        (q.x.abs() <= self.g && q.y.abs() <= self.g).then_some(d as f32)
    }

    /// [`GroundRows`] of the pixel centres, for the orthographic camera.
    fn ground_rows(&self, width: u32, height: u32) -> Option<GroundRows> {
        if self.proj.is_perspective() {
            return None;
        }
        let ss = self.ss as f32;
        let depth = (0..height)
            .map(|py| {
                let cy = ((py as f32 + 0.5) * ss) as f64;
                let d = self.proj.ground_depth(0.0, cy, self.zg)?;
                let q = self.proj.unproject(0.0, cy, d);
                (q.y.abs() <= self.g).then_some(d as f32)
            })
            .collect();
        let column = (0..width)
            .map(|px| {
                let cx = ((px as f32 + 0.5) * ss) as f64;
                self.proj.unproject(cx, 0.0, 0.0).x.abs() <= self.g
            })
            .collect();
        Some(GroundRows { depth, column })
    }

    fn backdrop_at(&self, y: f32) -> [f32; 3] {
        self.backdrop[(y.max(0.0) as usize).min(self.h - 1)]
    }

    /// The lit ground at sample (x, y) of depth `d`.
    #[inline(always)]
    fn ground_colour(&self, m: &ToMap, x: f32, y: f32, d: f32) -> [f32; 3] {
        self.ground_lit(self.shadow.light(m, x, y, d, self.ground_bias))
    }

    /// The ground receiving the fraction `lit` of the key light.
    #[inline(always)]
    fn ground_lit(&self, lit: f32) -> [f32; 3] {
        let e = AMBIENT + lit * self.ground_key + self.ground_fill;
        let g = GROUND_ALBEDO;
        [g[0] * e, g[1] * e, g[2] * e]
    }

    /// Ground or backdrop at a sample that sees no triangle.
    fn background(&self, m: &ToMap, x: f32, y: f32) -> [f32; 3] {
        match self.ground_depth(x as f64, y as f64) {
            Some(d) => self.ground_colour(m, x, y, d),
            None => self.backdrop_at(y),
        }
    }

    /// Triangle `t` at sample (x, y) of depth `depth`: Lambert and
    /// Blinn–Phong with the shading normal interpolated.
    fn shade_object(&self, m: &ToMap, t: usize, sxp: f32, syp: f32, depth: f32) -> [f32; 3] {
        let tri = &self.model.mesh.triangles[t];
        let s = &self.tris[t];
        let (dx, dy) = (sxp - s.a[0], syp - s.a[1]);
        let b1 = (dx * s.ca[1] - dy * s.ca[0]) / s.area;
        let b2 = (s.ba[0] * dy - s.ba[1] * dx) / s.area;
        let b0 = 1.0 - b1 - b2;
        let n = tri.n[0] * b0 as f64 + tri.n[1] * b1 as f64 + tri.n[2] * b2 as f64;
        let n = self.proj.turn_vector(&n).normalize();
        let lit = self.shadow.light(m, sxp, syp, depth, self.tri_bias[t]);
        let mat = &self.model.mesh.materials[self.model.tri_material[t]];
        let light = self.light;
        let diff = AMBIENT * (0.6 + 0.4 * n.z.max(0.0) as f32)
            + lit * light.key * n.dot(&self.key_dir).max(0.0) as f32
            + light.fill * n.dot(&self.fill_dir).max(0.0) as f32;
        let spec = if n.dot(&self.key_dir) > 0.0 && mat.specular > 0.0 {
            lit * light.key
                * SPECULAR_SCALE
                * mat.specular
                * (n.dot(&self.half_vec).max(0.0) as f32).powf(mat.shininess)
        } else {
            0.0
        };
        let al = mat.albedo;
        [
            al[0] * diff + spec,
            al[1] * diff + spec,
            al[2] * diff + spec,
        ]
    }

    /// The output image: a pixel whose samples all see the background, or
    /// all the same triangle, is shaded once at its centre (shading varies
    /// smoothly inside a triangle); edge pixels per sample.
    fn resolve(&self, buf: &Buffers, width: u32, height: u32) -> RgbImage {
        let gamma = Gamma::get();
        let m = self.shadow.map_from(&self.proj);
        let rows = self.ground_rows(width, height);
        let (ss, w) = (self.ss, self.w);
        let inv = 1.0 / (ss * ss) as f32;
        // The encoded colour of the wholly lit ground (`lit` is exactly 1
        // on most of it, and 1 · key = key), and below that of the
        // backdrop of each pixel row: the same bytes as encoding them per
        // pixel.
        let lit_ground = gamma.encode(self.ground_lit(1.0));
        let mut img = RgbImage::new(width, height);
        let row_bytes = width as usize * 3;
        if row_bytes == 0 {
            return img;
        }
        let raw: &mut [u8] = &mut img;
        for (py, row) in raw.chunks_exact_mut(row_bytes).enumerate() {
            let cy = ((py as f32) + 0.5) * ss as f32;
            let backdrop = gamma.encode(self.backdrop_at(cy));
            // The pixel row's `ss` rows of samples.
            let ids = &buf.id[py * ss * w..][..ss * w];
            for (px, pixel) in row.chunks_exact_mut(3).enumerate() {
                let first = ids[px * ss];
                let uniform = if ss == 2 {
                    let (a, b) = (&ids[2 * px..][..2], &ids[w + 2 * px..][..2]);
                    a[1] == first && b[0] == first && b[1] == first
                } else {
                    ids.chunks_exact(w)
                        .all(|r| r[px * ss..][..ss].iter().all(|&id| id == first))
                };
                let cx = ((px as f32) + 0.5) * ss as f32;
                let c = if !uniform {
                    gamma.encode(self.edge_pixel(&m, buf, px, py))
                } else if first != NONE {
                    let mut depth_sum = 0.0f32;
                    for sy in 0..ss {
                        let i = (py * ss + sy) * w + px * ss;
                        depth_sum += buf.depth[i..i + ss].iter().sum::<f32>();
                    }
                    gamma.encode(self.shade_object(&m, first as usize, cx, cy, depth_sum * inv))
                } else if let Some(r) = &rows {
                    match r.depth[py] {
                        Some(d) if r.column[px] => {
                            let lit = self.shadow.light(&m, cx, cy, d, self.ground_bias);
                            if lit == 1.0 {
                                lit_ground
                            } else {
                                gamma.encode(self.ground_lit(lit))
                            }
                        }
                        _ => backdrop,
                    }
                } else {
                    gamma.encode(self.background(&m, cx, cy))
                };
                pixel.copy_from_slice(&c);
            }
        }
        img
    }

    /// The mean linear colour of a pixel's samples.
    fn edge_pixel(&self, m: &ToMap, buf: &Buffers, px: usize, py: usize) -> [f32; 3] {
        let ss = self.ss;
        let mut acc = [0.0f32; 3];
        for sy in 0..ss {
            let y = py * ss + sy;
            for sx in 0..ss {
                let x = px * ss + sx;
                let i = y * self.w + x;
                let id = buf.id[i];
                let (sxp, syp) = (x as f32 + 0.5, y as f32 + 0.5);
                let c = if id == NONE {
                    self.background(m, sxp, syp)
                } else {
                    self.shade_object(m, id as usize, sxp, syp, buf.depth[i])
                };
                for k in 0..3 {
                    acc[k] += c[k];
                }
            }
        }
        let inv = 1.0 / (ss * ss) as f32;
        acc.map(|v| v * inv)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`ShadowMap::light`] as it was before the padded map: a bounds test
    /// per texel (the reference of the test below).
    fn light_bounded(sm: &ShadowMap, m: &ToMap, x: f32, y: f32, depth: f32, bias: f32) -> f32 {
        let [x, y, d] = match m {
            ToMap::Affine(m) => {
                let at = |r: &[f32; 4]| r[0] * x + r[1] * y + r[2] * depth + r[3];
                [at(&m[0]), at(&m[1]), at(&m[2])]
            }
            ToMap::Exact(proj) => sm.to_map(&proj.unproject(x as f64, y as f64, depth as f64)),
        };
        const OFF: f32 = 4096.0;
        const N: i32 = SHADOW_MAP_SIZE as i32;
        let (fx, fy) = (x - 0.5 + OFF, y - 0.5 + OFF);
        if !(fx >= OFF - 1.0 && fy >= OFF - 1.0 && fx < OFF + N as f32 && fy < OFF + N as f32) {
            return 1.0;
        }
        let (ix, iy) = (fx as i32, fy as i32);
        let (tx, ty) = (fx - ix as f32, fy - iy as f32);
        let (ix, iy) = (ix - OFF as i32, iy - OFF as i32);
        let db = d - bias;
        let lit = |i: i32, j: i32| -> f32 {
            if i < 0 || j < 0 || i >= N || j >= N {
                return 1.0;
            }
            if db <= sm.buf.depth[(j * N + i) as usize] {
                1.0
            } else {
                0.0
            }
        };
        let (l00, l10, l01, l11) = (
            lit(ix, iy),
            lit(ix + 1, iy),
            lit(ix, iy + 1),
            lit(ix + 1, iy + 1),
        );
        if l00 + l10 + l01 + l11 == 4.0 {
            return 1.0;
        }
        let top = l00 * (1.0 - tx) + l10 * tx;
        let bot = l01 * (1.0 - tx) + l11 * tx;
        1.0 - SHADOW_OPACITY * (1.0 - (top * (1.0 - ty) + bot * ty))
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
        /// The padded map's lookup is the bounded one, bit for bit: every
        /// sample of a view's ground (shadowed and lit, on and off the
        /// map) and random depths, including NaN, for both cameras.
        #[test]
        fn padded_shadow_lookup_is_the_bounded_one(
            seed in 0u64..1_000, theta in 0.0f64..6.3, perspective in proptest::bool::ANY,
            name in proptest::sample::select(vec!["plane_2", "O6", "biplane"]),
        ) {
            let model = crate::synth::model_by_name(name).expect("built-in model");
            let mut cam = TurntableCamera { width: 80, height: 60, ..Default::default() };
            if perspective {
                cam.projection = crate::synth::Projection::Perspective;
            }
            let light = Lighting::studio(0.0, 0.0, 1.0);
            let scene = Scene::new(&model, &cam, theta, &light);
            let m = scene.shadow.map_from(&scene.proj);
            let mut s = seed;
            let mut u = || {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut shadowed = 0;
            for y in 0..scene.h {
                for x in 0..scene.w {
                    let (sx, sy) = (x as f32 + 0.5, y as f32 + 0.5);
                    let depths = [
                        scene.ground_depth(sx as f64, sy as f64).unwrap_or(0.0),
                        (u() * 8.0 - 4.0) as f32,
                        f32::NAN,
                    ];
                    for d in depths {
                        for bias in [scene.ground_bias, scene.tri_bias[0]] {
                            let a = scene.shadow.light(&m, sx, sy, d, bias);
                            let b = light_bounded(&scene.shadow, &m, sx, sy, d, bias);
                            proptest::prop_assert_eq!(a.to_bits(), b.to_bits(), "{} {} {}", sx, sy, d);
                            shadowed += usize::from(a < 1.0);
                        }
                    }
                }
            }
            proptest::prop_assert!(shadowed > 0, "no sample in shadow: the test tests nothing");
        }
    }
}

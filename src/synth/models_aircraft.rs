//! Model Base I (paper, Fig. 8): seven aircraft — heli_1, heli_2, plane_1,
//! plane_2, plane_3, plane_4, biplane — built from boxes, prisms,
//! cylinders, cones, ellipsoids and discs, with features ⟨h v c⟩. Wheels,
//! propeller discs, tail rotors, engine intakes and exhausts are the
//! circles, seen face-on from some turntable angles only.
//!
//! Axes: x along the fuselage (nose at +x), y along the span, z up.

use super::mesh::{cuboid, cylinder, disc, ellipsoid, frustum, prism, Material, Mesh, Part, Place};
use super::{Model, ModelBaseKind};

/// Names of Model Base I.
pub const NAMES: [&str; 7] = [
    "heli_1", "heli_2", "plane_1", "plane_2", "plane_3", "plane_4", "biplane",
];

/// Segments of round primitives (15° each).
const SEG: usize = 24;

/// Orientation that turns a primitive's +z axis into +x.
fn to_x(p: Place) -> Place {
    p.rot(0.0, 90.0, 0.0)
}
/// ... into −x.
fn to_minus_x(p: Place) -> Place {
    p.rot(0.0, -90.0, 0.0)
}
/// ... into +y.
fn to_y(p: Place) -> Place {
    p.rot(-90.0, 0.0, 0.0)
}

struct Build {
    m: Mesh,
}

impl Build {
    fn new() -> Self {
        Build { m: Mesh::default() }
    }
    fn mat(&mut self, r: u8, g: u8, b: u8) -> usize {
        self.m.material(Material::rgb(r, g, b))
    }
    fn add(&mut self, part: Part, place: Place, mat: usize) {
        self.m.add(part, place, mat);
    }
    /// A box with its centre at (x, y, z).
    fn block(&mut self, size: [f64; 3], at: [f64; 3], mat: usize) {
        self.add(
            cuboid(size[0], size[1], size[2], false),
            Place::at(at[0], at[1], at[2]),
            mat,
        );
    }
    /// A wheel of radius r and width t, axle along y, centre at (x, y, z).
    fn wheel(&mut self, r: f64, t: f64, at: [f64; 3], mat: usize) {
        self.add(disc(r, t, SEG), to_y(Place::at(at[0], at[1], at[2])), mat);
    }
    /// A thin plate in plan (wing, stabiliser) of thickness t at height z.
    fn plate(&mut self, outline: &[(f64, f64)], t: f64, z: f64, mat: usize) {
        self.add(
            prism(outline, z - t / 2.0, z + t / 2.0),
            Place::at(0.0, 0.0, 0.0),
            mat,
        );
    }
    /// A thin vertical plate (fin) with the profile in the xz plane, of
    /// thickness t, centred on y.
    fn fin(&mut self, profile: &[(f64, f64)], t: f64, y: f64, mat: usize) {
        self.add(
            prism(profile, -t / 2.0, t / 2.0),
            Place::at(0.0, y, 0.0).rot(90.0, 0.0, 0.0),
            mat,
        );
    }
    /// A vertical strut (cylinder) from (x, y, z0) up to z1.
    fn strut(&mut self, r: f64, x: f64, y: f64, z0: f64, z1: f64, mat: usize) {
        self.add(cylinder(r, z1 - z0, 12), Place::at(x, y, z0), mat);
    }
}

fn heli_1() -> Mesh {
    let mut b = Build::new();
    let body = b.mat(200, 45, 40);
    let dark = b.mat(55, 55, 60);
    let glass =
        b.m.material(Material::rgb(60, 80, 95).with_specular(0.8, 60.0));
    // Cabin bubble and engine block.
    b.add(
        ellipsoid(0.95, 0.6, 0.62, SEG, 12),
        Place::at(0.25, 0.0, 1.05),
        glass,
    );
    b.block([0.9, 0.6, 0.45], [-0.55, 0.0, 1.15], body);
    // Tapering tail boom to the rear.
    b.add(
        frustum(0.17, 0.08, 2.3, SEG),
        to_minus_x(Place::at(-0.9, 0.0, 1.2)),
        body,
    );
    b.fin(
        &[(-3.3, 1.0), (-2.95, 1.0), (-3.05, 1.75), (-3.35, 1.75)],
        0.05,
        0.0,
        body,
    );
    b.block([0.3, 1.0, 0.04], [-2.9, 0.0, 1.15], body);
    // Tail rotor: a disc with its axis along y.
    b.wheel(0.33, 0.03, [-3.25, 0.12, 1.45], dark);
    // Mast, hub, two crossed two-blade rotors.
    b.strut(0.06, -0.1, 0.0, 1.37, 1.85, dark);
    b.add(cylinder(0.14, 0.1, SEG), Place::at(-0.1, 0.0, 1.82), dark);
    b.add(
        cuboid(4.4, 0.16, 0.03, false),
        Place::at(-0.1, 0.0, 1.88).rot(0.0, 0.0, 25.0),
        dark,
    );
    // Skids with four struts.
    for y in [-0.55, 0.55] {
        b.add(
            cylinder(0.05, 2.1, 12),
            to_x(Place::at(-0.9, y, 0.05)),
            dark,
        );
        for x in [-0.45, 0.55] {
            b.strut(0.035, x, y * 0.9, 0.08, 0.75, dark);
        }
    }
    b.m
}

fn heli_2() -> Mesh {
    let mut b = Build::new();
    let body = b.mat(88, 108, 62);
    let dark = b.mat(45, 48, 45);
    let glass =
        b.m.material(Material::rgb(50, 65, 80).with_specular(0.8, 60.0));
    // Box fuselage with a rounded nose.
    b.block([2.4, 0.95, 0.95], [0.0, 0.0, 0.95], body);
    b.add(
        ellipsoid(0.55, 0.47, 0.47, SEG, 12),
        Place::at(1.2, 0.0, 0.95),
        glass,
    );
    // Square tail boom, swept fin, stabiliser.
    b.block([2.2, 0.3, 0.3], [-2.3, 0.0, 1.2], body);
    b.fin(
        &[(-3.4, 1.2), (-2.9, 1.2), (-3.2, 2.1), (-3.5, 2.1)],
        0.06,
        0.0,
        body,
    );
    b.block([0.35, 1.3, 0.05], [-3.1, 0.0, 1.25], body);
    b.wheel(0.4, 0.03, [-3.25, -0.18, 1.75], dark);
    // Two engine pods on the roof (intakes face forward: circles).
    for y in [-0.25, 0.25] {
        b.add(
            cylinder(0.17, 0.9, SEG),
            to_x(Place::at(-0.5, y, 1.6)),
            dark,
        );
    }
    // Three-blade rotor.
    b.strut(0.07, 0.0, 0.0, 1.42, 2.05, dark);
    b.add(cylinder(0.2, 0.12, SEG), Place::at(0.0, 0.0, 2.0), dark);
    for k in 0..3 {
        let a = 10.0 + 120.0 * k as f64;
        let (c, s) = (a.to_radians().cos(), a.to_radians().sin());
        b.add(
            cuboid(2.3, 0.15, 0.03, false),
            Place::at(1.2 * c, 1.2 * s, 2.07).rot(0.0, 0.0, a),
            dark,
        );
    }
    // Tricycle wheels.
    b.wheel(0.17, 0.1, [1.0, 0.0, 0.17], dark);
    b.strut(0.04, 1.0, 0.0, 0.2, 0.5, dark);
    for y in [-0.6, 0.6] {
        b.wheel(0.22, 0.12, [-0.45, y, 0.22], dark);
        b.block([0.08, 0.2, 0.3], [-0.45, y * 0.8, 0.45], dark);
    }
    b.m
}

fn plane_1() -> Mesh {
    let mut b = Build::new();
    let body = b.mat(225, 185, 45);
    let trim = b.mat(40, 60, 120);
    let dark = b.mat(40, 40, 40);
    // Fuselage: cylinder, cowling, tapering tail cone.
    b.add(
        cylinder(0.3, 2.2, SEG),
        to_x(Place::at(-1.2, 0.0, 0.95)),
        body,
    );
    b.add(
        frustum(0.3, 0.2, 0.4, SEG),
        to_x(Place::at(1.0, 0.0, 0.95)),
        trim,
    );
    b.add(
        frustum(0.3, 0.07, 1.8, SEG),
        to_minus_x(Place::at(-1.2, 0.0, 0.95)),
        body,
    );
    // Low straight wing, stabiliser, fin.
    b.plate(
        &[(0.7, -2.6), (0.7, 2.6), (-0.2, 2.6), (-0.2, -2.6)],
        0.08,
        0.72,
        body,
    );
    b.plate(
        &[(-2.55, -0.85), (-2.55, 0.85), (-3.05, 0.85), (-3.05, -0.85)],
        0.05,
        0.98,
        body,
    );
    b.fin(
        &[(-3.1, 0.95), (-2.55, 0.95), (-2.95, 1.7), (-3.15, 1.7)],
        0.05,
        0.0,
        trim,
    );
    // Propeller disc and spinner.
    b.add(
        disc(0.62, 0.03, SEG),
        to_x(Place::at(1.45, 0.0, 0.95)),
        dark,
    );
    b.add(
        frustum(0.1, 0.0, 0.2, SEG),
        to_x(Place::at(1.45, 0.0, 0.95)),
        trim,
    );
    // Main wheels on struts, tail wheel.
    for y in [-0.8, 0.8] {
        b.wheel(0.2, 0.1, [0.35, y, 0.2], dark);
        b.strut(0.035, 0.35, y * 0.9, 0.25, 0.7, dark);
    }
    b.wheel(0.08, 0.05, [-2.75, 0.0, 0.08], dark);
    b.m
}

fn plane_2() -> Mesh {
    let mut b = Build::new();
    let white = b.mat(228, 228, 232);
    let grey = b.mat(170, 175, 182);
    let blue = b.mat(40, 75, 165);
    let dark = b.mat(60, 62, 66);
    // Long fuselage with a round nose and a tail cone.
    b.add(
        cylinder(0.36, 4.2, SEG),
        to_x(Place::at(-2.2, 0.0, 1.0)),
        white,
    );
    b.add(
        ellipsoid(0.75, 0.36, 0.36, SEG, 12),
        Place::at(2.0, 0.0, 1.0),
        white,
    );
    b.add(
        frustum(0.36, 0.1, 1.3, SEG),
        to_minus_x(Place::at(-2.2, 0.0, 1.0)),
        white,
    );
    // Swept low wing (one chevron through the fuselage).
    b.plate(
        &[
            (0.9, 0.0),
            (-0.6, 2.9),
            (-1.05, 2.9),
            (-0.55, 0.0),
            (-1.05, -2.9),
            (-0.6, -2.9),
        ],
        0.08,
        0.78,
        grey,
    );
    // Two engine nacelles under the wing: open-looking intakes are circles.
    for y in [-1.25, 1.25] {
        b.add(
            cylinder(0.21, 0.85, SEG),
            to_x(Place::at(-0.45, y, 0.55)),
            dark,
        );
        b.block([0.35, 0.06, 0.16], [-0.1, y, 0.7], grey);
    }
    // Swept tailplane and fin.
    b.plate(
        &[
            (-2.6, 0.0),
            (-3.2, 1.2),
            (-3.45, 1.2),
            (-3.3, 0.0),
            (-3.45, -1.2),
            (-3.2, -1.2),
        ],
        0.05,
        1.15,
        grey,
    );
    b.fin(
        &[(-3.45, 1.2), (-2.55, 1.2), (-3.2, 2.25), (-3.55, 2.25)],
        0.06,
        0.0,
        blue,
    );
    b.m
}

fn plane_3() -> Mesh {
    let mut b = Build::new();
    let body = b.mat(112, 126, 142);
    let dark = b.mat(50, 52, 58);
    let glass =
        b.m.material(Material::rgb(140, 110, 40).with_specular(0.9, 80.0));
    // Fuselage, long nose cone; the open exhaust is a circle from behind.
    b.add(
        cylinder(0.28, 2.6, SEG),
        to_x(Place::at(-1.8, 0.0, 0.62)),
        body,
    );
    b.add(
        frustum(0.28, 0.0, 1.3, SEG),
        to_x(Place::at(0.8, 0.0, 0.62)),
        body,
    );
    b.add(
        cylinder(0.22, 0.25, SEG),
        to_minus_x(Place::at(-1.8, 0.0, 0.62)),
        dark,
    );
    b.add(
        ellipsoid(0.5, 0.17, 0.17, SEG, 12),
        Place::at(0.55, 0.0, 0.88),
        glass,
    );
    // Delta wing, one tall fin, side intakes.
    b.plate(&[(0.5, 0.0), (-1.75, 1.9), (-1.75, -1.9)], 0.06, 0.52, body);
    b.fin(
        &[(-1.8, 0.85), (-1.0, 0.85), (-1.65, 1.85), (-1.9, 1.85)],
        0.05,
        0.0,
        body,
    );
    for y in [-0.36, 0.36] {
        b.block([0.9, 0.2, 0.3], [-0.2, y, 0.58], body);
    }
    // Landing gear.
    b.wheel(0.1, 0.06, [0.5, 0.0, 0.1], dark);
    b.strut(0.03, 0.5, 0.0, 0.12, 0.4, dark);
    for y in [-0.7, 0.7] {
        b.wheel(0.13, 0.08, [-0.9, y, 0.13], dark);
        b.strut(0.03, -0.9, y, 0.15, 0.5, dark);
    }
    b.m
}

fn plane_4() -> Mesh {
    let mut b = Build::new();
    let body = b.mat(192, 172, 120);
    let dark = b.mat(48, 48, 44);
    let glass =
        b.m.material(Material::rgb(45, 60, 75).with_specular(0.8, 60.0));
    // Boxy cargo fuselage, rounded nose, upswept tail.
    b.block([3.4, 0.62, 0.68], [0.0, 0.0, 0.78], body);
    b.add(
        ellipsoid(0.5, 0.31, 0.34, SEG, 12),
        Place::at(1.7, 0.0, 0.8),
        glass,
    );
    b.add(
        prism(
            &[(-1.7, 0.44), (-1.7, 1.12), (-3.0, 1.15), (-3.0, 0.98)],
            -0.25,
            0.25,
        ),
        Place::at(0.0, 0.0, 0.0).rot(90.0, 0.0, 0.0),
        body,
    );
    // High wing with two engines and propeller discs.
    b.plate(
        &[(0.75, -3.0), (0.75, 3.0), (-0.1, 3.0), (-0.1, -3.0)],
        0.08,
        1.16,
        body,
    );
    for y in [-1.35, 1.35] {
        b.add(
            cylinder(0.17, 1.05, SEG),
            to_x(Place::at(-0.2, y, 1.05)),
            body,
        );
        b.add(disc(0.58, 0.03, SEG), to_x(Place::at(0.9, y, 1.05)), dark);
    }
    // T-tail.
    b.fin(
        &[(-3.0, 1.1), (-2.4, 1.1), (-2.75, 1.95), (-3.05, 1.95)],
        0.06,
        0.0,
        body,
    );
    b.plate(
        &[(-2.7, -0.95), (-2.7, 0.95), (-3.1, 0.95), (-3.1, -0.95)],
        0.05,
        1.97,
        body,
    );
    // Twin main wheels on each side, nose wheel.
    for y in [-0.42, 0.42] {
        for x in [-0.55, -0.1] {
            b.wheel(0.16, 0.1, [x, y, 0.16], dark);
        }
    }
    b.wheel(0.12, 0.08, [1.35, 0.0, 0.12], dark);
    b.strut(0.03, 1.35, 0.0, 0.15, 0.45, dark);
    b.m
}

fn biplane() -> Mesh {
    let mut b = Build::new();
    let wing = b.mat(175, 35, 35);
    let body = b.mat(232, 220, 188);
    let dark = b.mat(40, 36, 34);
    // Fuselage, round cowling, tail cone.
    b.add(
        cylinder(0.29, 1.5, SEG),
        to_x(Place::at(-0.6, 0.0, 0.9)),
        body,
    );
    b.add(
        cylinder(0.31, 0.35, SEG),
        to_x(Place::at(0.9, 0.0, 0.9)),
        wing,
    );
    b.add(
        frustum(0.29, 0.06, 2.0, SEG),
        to_minus_x(Place::at(-0.6, 0.0, 0.9)),
        body,
    );
    // Lower and upper wings, interplane and cabane struts.
    b.plate(
        &[(0.6, -2.2), (0.6, 2.2), (-0.2, 2.2), (-0.2, -2.2)],
        0.06,
        0.62,
        wing,
    );
    b.plate(
        &[(0.8, -2.45), (0.8, 2.45), (0.0, 2.45), (0.0, -2.45)],
        0.06,
        1.5,
        wing,
    );
    for y in [-1.7, 1.7] {
        for x in [0.05, 0.5] {
            b.strut(0.03, x, y, 0.65, 1.47, dark);
        }
    }
    for y in [-0.25, 0.25] {
        b.strut(0.025, 0.35, y, 1.15, 1.47, dark);
    }
    // Tail.
    b.plate(
        &[(-2.0, -0.8), (-2.0, 0.8), (-2.5, 0.8), (-2.5, -0.8)],
        0.05,
        0.92,
        wing,
    );
    b.fin(
        &[(-2.6, 0.9), (-2.05, 0.9), (-2.4, 1.55), (-2.62, 1.55)],
        0.05,
        0.0,
        wing,
    );
    // Propeller disc, big wheels on V struts.
    b.add(disc(0.55, 0.03, SEG), to_x(Place::at(1.3, 0.0, 0.9)), dark);
    for y in [-0.5, 0.5] {
        b.wheel(0.26, 0.1, [0.55, y, 0.26], dark);
        b.strut(0.03, 0.55, y * 0.8, 0.3, 0.7, dark);
    }
    b.m
}

/// A model of Model Base I by name.
pub fn by_name(name: &str) -> Option<Model> {
    let mesh = match name {
        "heli_1" => heli_1(),
        "heli_2" => heli_2(),
        "plane_1" => plane_1(),
        "plane_2" => plane_2(),
        "plane_3" => plane_3(),
        "plane_4" => plane_4(),
        "biplane" => biplane(),
        _ => return None,
    };
    Some(Model::new(name, ModelBaseKind::Aircraft, mesh))
}

/// All of Model Base I, in order.
pub fn all() -> Vec<Model> {
    NAMES.iter().filter_map(|n| by_name(n)).collect()
}

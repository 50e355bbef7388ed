//! A mesh fixture shared by the integration tests and `benches/sphere.rs`
//! (which includes this file by path).

/// OFF text of a cone of height 1 over the regular n-gon of radius 1 (the
/// base one polygon of n vertices, n side triangles), 6 decimals: the
/// `mesh_100k_face` benchmark's mesh and issue #17 case 6's.
pub fn cone_off(n: usize) -> String {
    let mut s = format!("OFF\n{} {} 0\n", n + 1, n + 1);
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        s += &format!("{:.6} {:.6} 0\n", a.cos(), a.sin());
    }
    s += "0 0 1\n";
    s += &n.to_string();
    for i in (0..n).rev() {
        s += &format!(" {i}");
    }
    s += "\n";
    for i in 0..n {
        s += &format!("3 {i} {} {n}\n", (i + 1) % n);
    }
    s
}

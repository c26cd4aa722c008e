//! A rigid body's mass properties and the parallel-axis theorem.

use crate::geometry::{Aabb, Mesh};
use nalgebra::{Matrix3, Point3, Vector3};
use parry3d_f64::mass_properties::MassProperties;

/// Millimetres to metres.
pub const M_PER_MM: f64 = 1e-3;

/// Mass properties of a rigid body, SI units, in the module frame's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of mass, m.
    pub com_m: Point3<f64>,
    /// Inertia tensor about the centre of mass, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

impl RigidBody {
    /// A body with no mass (the identity of [`RigidBody::combine`]).
    pub fn zero() -> Self {
        Self {
            mass_kg: 0.0,
            com_m: Point3::origin(),
            inertia_kg_m2: Matrix3::zeros(),
        }
    }

    /// A uniform solid box of `mass_kg` filling `aabb` (mm). Closed form:
    /// I_xx = m (b² + c²) / 12 with b, c the other two edges.
    ///
    /// ```
    /// use modgen::geometry::{cuboid, Aabb};
    /// use modgen::mass::RigidBody;
    /// use nalgebra::Point3;
    /// // A 100 × 20 × 10 mm urethane bar (1150 kg/m³): 23 g.
    /// let (min, max) = (Point3::new(0.0, 0.0, 0.0), Point3::new(100.0, 20.0, 10.0));
    /// let exact = RigidBody::uniform_box(0.023, &Aabb { min, max });
    /// let meshed = RigidBody::from_mesh(&cuboid(min, max).unwrap(), 1150.0);
    /// assert!((meshed.mass_kg - 0.023).abs() < 1e-12);
    /// // About y: m (a² + c²) / 12 = 0.023 × (0.1² + 0.01²) / 12.
    /// assert!((exact.inertia_kg_m2[(1, 1)] - 0.023 * (0.01 + 0.0001) / 12.0).abs() < 1e-15);
    /// assert!((meshed.inertia_kg_m2[(1, 1)] - exact.inertia_kg_m2[(1, 1)]).abs() < 1e-15);
    /// ```
    pub fn uniform_box(mass_kg: f64, aabb: &Aabb) -> Self {
        let s = aabb.size() * M_PER_MM;
        let (a2, b2, c2) = (s.x * s.x, s.y * s.y, s.z * s.z);
        let inertia =
            Matrix3::from_diagonal(&Vector3::new(b2 + c2, a2 + c2, a2 + b2)) * (mass_kg / 12.0);
        Self {
            mass_kg,
            com_m: aabb.center() * M_PER_MM,
            inertia_kg_m2: inertia,
        }
    }

    /// A uniform solid of `density_kg_m3` bounded by a closed mesh in mm.
    pub fn from_mesh(mesh: &Mesh, density_kg_m3: f64) -> Self {
        let vertices: Vec<Point3<f64>> = mesh.vertices.iter().map(|p| p * M_PER_MM).collect();
        let mp = MassProperties::from_trimesh(density_kg_m3, &vertices, &mesh.triangles);
        Self {
            mass_kg: mp.mass(),
            com_m: mp.local_com,
            inertia_kg_m2: mp.reconstruct_inertia_matrix(),
        }
    }

    /// A uniform solid of total `mass_kg` with the shape of a closed mesh (mm).
    pub fn from_mesh_with_mass(mesh: &Mesh, mass_kg: f64) -> Self {
        let volume_m3 = mesh.signed_volume() * M_PER_MM.powi(3);
        Self::from_mesh(mesh, mass_kg / volume_m3)
    }

    /// The same body moved by `offset_m`.
    pub fn translated(&self, offset_m: Vector3<f64>) -> Self {
        Self {
            com_m: self.com_m + offset_m,
            ..*self
        }
    }

    /// Inertia about a point `p_m` (parallel-axis theorem):
    /// I_p = I_c + m (|d|² E − d dᵀ), d = c − p.
    pub fn inertia_about(&self, p_m: &Point3<f64>) -> Matrix3<f64> {
        let d = self.com_m - p_m;
        self.inertia_kg_m2
            + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * self.mass_kg
    }

    /// One rigid body made of several.
    pub fn combine<'a>(bodies: impl IntoIterator<Item = &'a RigidBody> + Clone) -> Self {
        let mass: f64 = bodies.clone().into_iter().map(|b| b.mass_kg).sum();
        if mass <= 0.0 {
            return Self::zero();
        }
        let com = Point3::from(
            bodies
                .clone()
                .into_iter()
                .map(|b| b.com_m.coords * b.mass_kg)
                .sum::<Vector3<f64>>()
                / mass,
        );
        let inertia = bodies.into_iter().map(|b| b.inertia_about(&com)).sum();
        Self {
            mass_kg: mass,
            com_m: com,
            inertia_kg_m2: inertia,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{cuboid, cylinder_between, difference, segments_for_radius, Axis};
    use approx::assert_relative_eq;

    fn aabb(min: [f64; 3], max: [f64; 3]) -> Aabb {
        Aabb {
            min: Point3::from(min),
            max: Point3::from(max),
        }
    }

    #[test]
    fn mesh_box_matches_closed_form() {
        let b = aabb([-10.0, -20.0, -5.0], [30.0, 0.0, 15.0]);
        let mesh = cuboid(b.min, b.max).unwrap();
        let body = RigidBody::from_mesh(&mesh, 1150.0);
        let mass = 40.0 * 20.0 * 20.0 * 1e-9 * 1150.0;
        let exact = RigidBody::uniform_box(mass, &b);
        assert_relative_eq!(body.mass_kg, mass, max_relative = 1e-12);
        assert_relative_eq!(body.com_m, exact.com_m, epsilon = 1e-15);
        assert_relative_eq!(
            body.inertia_kg_m2,
            exact.inertia_kg_m2,
            epsilon = 1e-15,
            max_relative = 1e-9
        );
    }

    /// A regular N-gon prism has, about its axis, I = m r² (2 + cos(2π/N)) / 6
    /// (sum over its N triangles); across the axis I = m (3 r_g² + h²)/12 with
    /// the polygon's r_g² = r² (2 + cos(2π/N)) / 6 as well.
    #[test]
    fn mesh_cylinder_matches_polygon_prism_closed_form() {
        let (r, h) = (6.0, 20.0);
        let mesh = cylinder_between(Axis::Z, Point3::origin(), r, 0.0, h).unwrap();
        let n = segments_for_radius(r) as f64;
        let area = 0.5 * n * r * r * (std::f64::consts::TAU / n).sin();
        let rho = 1000.0;
        let mass = area * h * 1e-9 * rho;
        let body = RigidBody::from_mesh(&mesh, rho);
        let rg2 = (r * 1e-3).powi(2) * (2.0 + (std::f64::consts::TAU / n).cos()) / 6.0;
        assert_relative_eq!(body.mass_kg, mass, max_relative = 1e-12);
        assert_relative_eq!(body.inertia_kg_m2[(2, 2)], mass * rg2, max_relative = 1e-9);
        // Across the axis: half the polar term plus the length term.
        assert_relative_eq!(
            body.inertia_kg_m2[(0, 0)],
            mass * (rg2 / 2.0 + (h * 1e-3).powi(2) / 12.0),
            max_relative = 1e-9
        );
        assert_relative_eq!(body.com_m.z, h * 0.5e-3, max_relative = 1e-12);
    }

    /// A plate with a through-hole: the plate minus the hole's own body.
    #[test]
    fn box_with_through_hole_is_plate_minus_cylinder() {
        let plate_box = aabb([0.0, 0.0, 0.0], [40.0, 30.0, 8.0]);
        let plate = cuboid(plate_box.min, plate_box.max).unwrap();
        let tool = cylinder_between(Axis::Z, Point3::new(12.0, 15.0, 0.0), 5.0, -1.0, 9.0).unwrap();
        let holed = difference(&plate, &tool).unwrap();
        let rho = 1150.0;
        let core = cylinder_between(Axis::Z, Point3::new(12.0, 15.0, 0.0), 5.0, 0.0, 8.0).unwrap();
        let (p, c) = (
            RigidBody::from_mesh(&plate, rho),
            RigidBody::from_mesh(&core, rho),
        );
        let expected_mass = p.mass_kg - c.mass_kg;
        let expected_com =
            (p.com_m.coords * p.mass_kg - c.com_m.coords * c.mass_kg) / expected_mass;
        let got = RigidBody::from_mesh(&holed, rho);
        assert_relative_eq!(got.mass_kg, expected_mass, max_relative = 1e-9);
        assert_relative_eq!(got.com_m.coords, expected_com, epsilon = 1e-12);
        let o = Point3::from(expected_com);
        let expected_i = p.inertia_about(&o) - c.inertia_about(&o);
        assert_relative_eq!(
            got.inertia_kg_m2,
            expected_i,
            epsilon = 1e-14,
            max_relative = 1e-7
        );
    }

    #[test]
    fn combining_two_halves_gives_the_whole() {
        let left = RigidBody::uniform_box(1.0, &aabb([0.0, 0.0, 0.0], [10.0, 10.0, 10.0]));
        let right = RigidBody::uniform_box(1.0, &aabb([10.0, 0.0, 0.0], [20.0, 10.0, 10.0]));
        let whole = RigidBody::uniform_box(2.0, &aabb([0.0, 0.0, 0.0], [20.0, 10.0, 10.0]));
        let c = RigidBody::combine([&left, &right]);
        assert_relative_eq!(c.mass_kg, 2.0);
        assert_relative_eq!(c.com_m, whole.com_m, epsilon = 1e-15);
        assert_relative_eq!(c.inertia_kg_m2, whole.inertia_kg_m2, epsilon = 1e-15);
    }
}

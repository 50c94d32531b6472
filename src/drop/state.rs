//! The one place that knows the state layout.
//!
//! 28 degrees of freedom (paper section 2): rotor 16 (shaft x, y, z, theta_x, theta_y, spin;
//! flywheel and motor x, y, z, theta_x, theta_y), top CB 5 (inner race x, y, spin; outer race
//! x, y), bottom CB 7 (inner race x, y, z, spin; outer race x, y, z). The state holds the 28
//! positions, then the 28 velocities, then quadratures (heat, impulses, work terms).
//!
//! The rotor's spin is stored as its deviation from the initial spin, `w - w0` (and the spin
//! angle as `theta - w0 t`), so that the relative tolerance acts on the small change the
//! contacts make rather than on 40 000 rpm; the energy account then keeps its accuracy.

/// Degrees of freedom.
pub const NDOF: usize = 28;
/// Quadrature states.
pub const NQ: usize = 16;
/// State size.
pub const N: usize = 2 * NDOF + NQ;

// Positions (velocities are at the same index + NDOF).
/// Shaft x.
pub const XR: usize = 0;
/// Shaft y.
pub const YR: usize = 1;
/// Shaft z (down).
pub const ZR: usize = 2;
/// Shaft tilt about x.
pub const TXR: usize = 3;
/// Shaft tilt about y.
pub const TYR: usize = 4;
/// Rotor spin angle less `w0 t`.
pub const SPIN: usize = 5;
/// Flywheel x.
pub const XF: usize = 6;
/// Flywheel y.
pub const YF: usize = 7;
/// Flywheel z.
pub const ZF: usize = 8;
/// Flywheel tilt x.
pub const TXF: usize = 9;
/// Flywheel tilt y.
pub const TYF: usize = 10;
/// Motor x.
pub const XM: usize = 11;
/// Motor y.
pub const YM: usize = 12;
/// Motor z.
pub const ZM: usize = 13;
/// Motor tilt x.
pub const TXM: usize = 14;
/// Motor tilt y.
pub const TYM: usize = 15;
/// Top inner race x.
pub const XI1: usize = 16;
/// Top inner race y.
pub const YI1: usize = 17;
/// Top inner race spin angle.
pub const SI1: usize = 18;
/// Top outer race x.
pub const XO1: usize = 19;
/// Top outer race y.
pub const YO1: usize = 20;
/// Bottom inner race x.
pub const XI2: usize = 21;
/// Bottom inner race y.
pub const YI2: usize = 22;
/// Bottom inner race z.
pub const ZI2: usize = 23;
/// Bottom inner race spin angle.
pub const SI2: usize = 24;
/// Bottom outer race x.
pub const XO2: usize = 25;
/// Bottom outer race y.
pub const YO2: usize = 26;
/// Bottom outer race z.
pub const ZO2: usize = 27;

/// The five position indices of a rigid rotor body (x, y, z, tilt about x, tilt about y);
/// its velocities are the same group shifted by [`NDOF`] ([`Body::vel`]). The right-hand
/// side and the energy account name a body by its group ([`SHAFT`], [`FLYWHEEL`],
/// [`MOTOR`]) instead of repeating the index list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Body {
    /// Lateral x.
    pub x: usize,
    /// Lateral y.
    pub y: usize,
    /// Axial z (down).
    pub z: usize,
    /// Tilt about x.
    pub tx: usize,
    /// Tilt about y.
    pub ty: usize,
}

impl Body {
    /// The same body's velocity indices.
    #[inline]
    pub const fn vel(self) -> Body {
        Body { x: v(self.x), y: v(self.y), z: v(self.z), tx: v(self.tx), ty: v(self.ty) }
    }
}

/// The shaft's group (its spin, [`SPIN`], is apart).
pub const SHAFT: Body = Body { x: XR, y: YR, z: ZR, tx: TXR, ty: TYR };
/// The flywheel's group.
pub const FLYWHEEL: Body = Body { x: XF, y: YF, z: ZF, tx: TXF, ty: TYF };
/// The motor's group.
pub const MOTOR: Body = Body { x: XM, y: YM, z: ZM, tx: TXM, ty: TYM };

/// The lateral indices of one catcher bearing's races: inner race x, y, spin angle; outer
/// race x, y (the bottom CB's axial pair, [`ZI2`] and [`ZO2`], is apart).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Races {
    /// Inner race x.
    pub xi: usize,
    /// Inner race y.
    pub yi: usize,
    /// Inner race spin angle.
    pub spin: usize,
    /// Outer race x.
    pub xo: usize,
    /// Outer race y.
    pub yo: usize,
}

/// The top CB's races.
pub const TOP_CB: Races = Races { xi: XI1, yi: YI1, spin: SI1, xo: XO1, yo: YO1 };
/// The bottom CB's races (lateral and spin).
pub const BOTTOM_CB: Races = Races { xi: XI2, yi: YI2, spin: SI2, xo: XO2, yo: YO2 };

/// Velocity index of position index `i`.
#[inline]
pub const fn v(i: usize) -> usize {
    i + NDOF
}

// Quadratures.
const Q0: usize = 2 * NDOF;
/// Drag heat, top CB, J.
pub const Q_DRAG1: usize = Q0;
/// Drag heat, bottom CB, J.
pub const Q_DRAG2: usize = Q0 + 1;
/// Contact (sliding) heat, top CB, J.
pub const Q_CONT1: usize = Q0 + 2;
/// Contact (sliding) heat, bottom CB, incl. axial face sliding, J.
pub const Q_CONT2: usize = Q0 + 3;
/// Radial impulse, top CB, N s.
pub const Q_IMP1: usize = Q0 + 4;
/// Radial impulse, bottom CB, N s.
pub const Q_IMP2: usize = Q0 + 5;
/// Axial impulse, N s.
pub const Q_IMPZ: usize = Q0 + 6;
/// Energy dissipated in the hub dampers, J.
pub const Q_DHUB: usize = Q0 + 7;
/// Energy dissipated in the bearing dampers C_b, C_ba and the face contact's Hunt-Crossley
/// damping (`contact.face_damping_s_per_m`), J.
pub const Q_DCB: usize = Q0 + 8;
/// Energy dissipated in the support dampers C_s, C_sa, J.
pub const Q_DSUP: usize = Q0 + 9;
/// Work of the unbalance forces, J.
pub const Q_WUNB: usize = Q0 + 10;
/// Work of the non-conservative (antisymmetric cross-coupled) hub stiffness, J.
pub const Q_WCROSS: usize = Q0 + 11;
/// Energy put into the bearing springs by their speed-dependent stiffness
/// (`integral of 1/2 dK/dt d^2`), J.
pub const Q_WPARAM: usize = Q0 + 12;
/// Backward-whirl integral, top CB: `integral of max(0, -(dx dy' - dy dx'))/c^2`, rad.
pub const Q_BW1: usize = Q0 + 13;
/// Backward-whirl integral, bottom CB, rad.
pub const Q_BW2: usize = Q0 + 14;
/// Contact time (either CB in radial contact), s.
pub const Q_TCONT: usize = Q0 + 15;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_and_race_groups_cover_every_degree_of_freedom_once() {
        let mut seen = [0u32; NDOF];
        for b in [SHAFT, FLYWHEEL, MOTOR] {
            for i in [b.x, b.y, b.z, b.tx, b.ty] {
                seen[i] += 1;
            }
            let bv = b.vel();
            assert_eq!([bv.x, bv.tx], [b.x + NDOF, b.tx + NDOF]);
        }
        for r in [TOP_CB, BOTTOM_CB] {
            for i in [r.xi, r.yi, r.spin, r.xo, r.yo] {
                seen[i] += 1;
            }
        }
        for i in [SPIN, ZI2, ZO2] {
            seen[i] += 1;
        }
        assert_eq!(seen, [1; NDOF]);
    }
}

//! What a bed is like: area-fraction profile, bulk packing fraction, surface height, coordination,
//! overlaps. Used by `aeolian bed`, by the tests, and by the driver to place the wind column and the
//! grounded plane at the measured surface (DESIGN section 1).

use glam::DVec2;

use crate::Bed;
use crate::grid::CellGrid;

/// Two disks (or a disk and the floor) whose gap is below this fraction of the sum of radii count
/// as touching. A generated bed's tangencies are exact to a few ulps; settled beds overlap slightly.
pub const CONTACT_TOLERANCE: f64 = 1e-9;

/// Area of a circular cap of height `t` in `[0, r]` cut from a disk of radius `r`, in a form that
/// stays accurate for thin caps (`acos(1 − s) = 2 asin(√(s/2))` avoids the cancellation of the
/// textbook formula near `t = 0`).
fn cap_area(r: f64, t: f64) -> f64 {
    let t = t.clamp(0.0, r);
    2.0 * r * r * (t / (2.0 * r)).sqrt().asin() - (r - t) * (t * (2.0 * r - t)).sqrt()
}

/// Area of the part of a disk of radius `r` below a horizontal line at height `h` above its centre.
fn disk_area_below(r: f64, h: f64) -> f64 {
    if h >= 0.0 {
        std::f64::consts::PI * r * r - cap_area(r, r - h)
    } else {
        cap_area(r, r + h)
    }
}

/// Exact area of disks inside the horizontal band `[y0, y1]`, divided by the band's area.
pub fn area_fraction_in_band(bed: &Bed, y0: f64, y1: f64) -> f64 {
    let area: f64 = bed
        .centers
        .iter()
        .zip(&bed.radii)
        .filter(|(c, r)| c.y + **r > y0 && c.y - **r < y1)
        .map(|(c, r)| disk_area_below(*r, y1 - c.y) - disk_area_below(*r, y0 - c.y))
        .sum();
    area / (bed.length * (y1 - y0))
}

/// Area fraction in horizontal bins of height `bin` from the floor to the top of the bed.
/// Returns `(bin centre height (m), area fraction)` pairs.
pub fn area_fraction_profile(bed: &Bed, bin: f64) -> Vec<(f64, f64)> {
    let top = bed.top();
    let nbins = (top / bin).ceil().max(1.0) as usize;
    let mut area = vec![0.0; nbins];
    for (c, &r) in bed.centers.iter().zip(&bed.radii) {
        let k0 = (((c.y - r) / bin).floor().max(0.0)) as usize;
        let k1 = (((c.y + r) / bin).floor() as usize).min(nbins - 1);
        for (k, a) in area.iter_mut().enumerate().take(k1 + 1).skip(k0) {
            let (y0, y1) = (k as f64 * bin, (k + 1) as f64 * bin);
            *a += disk_area_below(r, y1 - c.y) - disk_area_below(r, y0 - c.y);
        }
    }
    area.iter()
        .enumerate()
        .map(|(k, a)| ((k as f64 + 0.5) * bin, a / (bed.length * bin)))
        .collect()
}

/// The band used for the bulk packing fraction: away from the floor (where the wall orders the
/// first layers) and from the surface (where the bed thins out). `[2 D̄, top − 3 D̄]`, or the middle
/// half of the bed when it is too thin for that.
pub fn bulk_band(bed: &Bed) -> (f64, f64) {
    let d = bed.mean_diameter();
    let top = bed.top();
    let (y0, y1) = (2.0 * d, top - 3.0 * d);
    if y1 - y0 >= d {
        (y0, y1)
    } else {
        (0.25 * top, 0.75 * top)
    }
}

/// Bulk area fraction (the "packing fraction" of the bed), measured exactly in [`bulk_band`].
pub fn bulk_packing_fraction(bed: &Bed) -> f64 {
    let (y0, y1) = bulk_band(bed);
    area_fraction_in_band(bed, y0, y1)
}

/// The bed surface height `y_s` (m) (DESIGN section 1): the height at which the area fraction,
/// averaged along x in bins of a quarter mean diameter, first falls below half of the bulk value,
/// scanning upward from the bulk band; linearly interpolated between bin centres.
pub fn surface_height(bed: &Bed) -> f64 {
    if bed.centers.is_empty() {
        return 0.0;
    }
    let d = bed.mean_diameter();
    let bin = 0.25 * d;
    let profile = area_fraction_profile(bed, bin);
    let half = 0.5 * bulk_packing_fraction(bed);
    let (start, _) = bulk_band(bed);
    let mut prev: Option<(f64, f64)> = None;
    for &(y, phi) in &profile {
        if y < start {
            continue;
        }
        if phi < half {
            return match prev {
                Some((y0, p0)) if p0 > phi => y0 + (p0 - half) / (p0 - phi) * (y - y0),
                _ => y,
            };
        }
        prev = Some((y, phi));
    }
    bed.top()
}

/// Contacts of a bed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coordination {
    /// Grain–grain contacts (pairs).
    pub grain_contacts: usize,
    /// Grain–floor contacts.
    pub wall_contacts: usize,
    /// Mean contacts per grain, floor contacts included: `(2 grain + wall) / n`.
    pub mean: f64,
    /// Mean grain–grain contacts per grain, `2 grain / n` (what LAMMPS's `contact/atom` counts).
    pub mean_grain_grain: f64,
}

/// Visits every pair of disks closer than `R_i + R_j + reach·(R_i + R_j)`, periodic in x, with the
/// periodic separation vector `c_i − c_j` and its length.
fn for_each_close_pair(bed: &Bed, reach: f64, mut f: impl FnMut(usize, usize, DVec2, f64)) {
    let rmax = bed.radii.iter().copied().fold(0.0, f64::max);
    let cutoff = 2.0 * rmax * (1.0 + reach);
    let mut grid = CellGrid::new(bed.length, cutoff);
    for (i, c) in bed.centers.iter().enumerate() {
        grid.insert(i, *c);
    }
    for (i, ci) in bed.centers.iter().enumerate() {
        grid.for_each_near(*ci, cutoff, |j| {
            if j <= i {
                return;
            }
            let mut d = *ci - bed.centers[j];
            d.x -= bed.length * (d.x / bed.length).round();
            let dist = d.length();
            let sum = bed.radii[i] + bed.radii[j];
            if dist < sum * (1.0 + reach) {
                f(i, j, d, dist);
            }
        });
    }
}

/// Counts contacts: grain pairs with gap below `tolerance · (R_i + R_j)` and grains within
/// `tolerance · R` of the floor.
pub fn coordination(bed: &Bed, tolerance: f64) -> Coordination {
    let mut grain_contacts = 0;
    for_each_close_pair(bed, tolerance, |_, _, _, _| grain_contacts += 1);
    let wall_contacts = bed
        .centers
        .iter()
        .zip(&bed.radii)
        .filter(|(c, r)| c.y - **r < tolerance * **r)
        .count();
    let n = bed.len().max(1) as f64;
    Coordination {
        grain_contacts,
        wall_contacts,
        mean: (2 * grain_contacts + wall_contacts) as f64 / n,
        mean_grain_grain: 2.0 * grain_contacts as f64 / n,
    }
}

/// Largest overlap of two disks, or of a disk with the floor, relative to the smaller radius
/// (0 when nothing overlaps).
pub fn max_relative_overlap(bed: &Bed) -> f64 {
    let mut worst: f64 = 0.0;
    for_each_close_pair(bed, 0.0, |i, j, _, dist| {
        let overlap = bed.radii[i] + bed.radii[j] - dist;
        worst = worst.max(overlap / bed.radii[i].min(bed.radii[j]));
    });
    for (c, r) in bed.centers.iter().zip(&bed.radii) {
        worst = worst.max((r - c.y) / r);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square lattice of touching disks: area fraction π/4, every grain four contacts
    /// (bottom row: three grains and the floor).
    fn square_lattice(nx: usize, ny: usize, r: f64) -> Bed {
        let mut bed = Bed::new(nx as f64 * 2.0 * r);
        for j in 0..ny {
            for i in 0..nx {
                bed.push(
                    DVec2::new((2 * i + 1) as f64 * r, (2 * j + 1) as f64 * r),
                    r,
                );
            }
        }
        bed
    }

    #[test]
    fn square_lattice_has_quarter_pi_packing_and_four_contacts() {
        let bed = square_lattice(20, 20, 1e-4);
        let phi = bulk_packing_fraction(&bed);
        assert!((phi - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{phi}");
        let c = coordination(&bed, CONTACT_TOLERANCE);
        // 20 x 20 lattice, periodic in x: 20 horizontal + 19 vertical pair rows of 20.
        assert_eq!(c.grain_contacts, 20 * 20 + 19 * 20);
        assert_eq!(c.wall_contacts, 20);
        // Lattice positions are exact to rounding: any overlap is a few ulps.
        assert!(max_relative_overlap(&bed) < 1e-13);
    }

    #[test]
    fn surface_of_a_hexagonal_lattice_is_where_its_top_row_thins_to_half_the_bulk() {
        // Hexagonal rows (spacing √3 r, alternate rows shifted by r). Above the top row's centre only
        // that row contributes, with area fraction √(1 − u²) at u = (y − y_row)/r; the bulk value is
        // π/(2√3). The surface is where √(1 − u²) = π/(4√3). Bins of r/2 smear the crossing by less
        // than a quarter radius.
        let (r, nx, ny) = (1e-4, 20, 16);
        let mut bed = Bed::new(nx as f64 * 2.0 * r);
        let dy = 3f64.sqrt() * r;
        for j in 0..ny {
            for i in 0..nx {
                let x = (2 * i + 1) as f64 * r + if j % 2 == 1 { r } else { 0.0 };
                bed.push(DVec2::new(x, r + j as f64 * dy), r);
            }
        }
        let bulk = std::f64::consts::PI / (2.0 * 3f64.sqrt());
        // The bulk band (≈ 17 r thick) cuts the rows at arbitrary heights: the partial row at each
        // end can shift the band average by at most ±0.3 · 1.7 r / 17 r ≈ 0.03.
        assert!((bulk_packing_fraction(&bed) - bulk).abs() < 0.03);
        let half = 0.5 * bulk;
        let expected = r + (ny - 1) as f64 * dy + r * (1.0 - half * half).sqrt();
        let ys = surface_height(&bed);
        assert!(
            (ys - expected).abs() < 0.25 * r,
            "surface {ys}, expected {expected}"
        );
    }

    #[test]
    fn band_area_is_exact_for_a_single_disk() {
        let mut bed = Bed::new(1.0);
        bed.push(DVec2::new(0.5, 0.5), 0.1);
        let full = area_fraction_in_band(&bed, 0.0, 1.0);
        assert!((full - std::f64::consts::PI * 0.01).abs() < 1e-15);
        let upper = area_fraction_in_band(&bed, 0.5, 1.0) * 0.5;
        assert!((upper - std::f64::consts::PI * 0.01 / 2.0).abs() < 1e-15);
    }
}

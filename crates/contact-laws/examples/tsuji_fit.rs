//! LAMMPS's `damping tsuji` polynomial against the exact calibration of the
//! restitution dashpot under Hertz: prints e, the exact β, LAMMPS's β and
//! the restitution LAMMPS's β gives.
//!
//! `cargo run --release -p contact-laws --example tsuji_fit`
use contact_laws::RestitutionDashpot;

fn main() {
    println!("| e | exact β | LAMMPS β(e) | e from LAMMPS β |");
    println!("|---|---|---|---|");
    for e in [0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95] {
        let exact = RestitutionDashpot::from_restitution(1.5, e).unwrap();
        let poly = RestitutionDashpot::lammps_tsuji(e).unwrap();
        println!(
            "| {e} | {:.4} | {:.4} | {:.4} |",
            exact.beta,
            poly.beta,
            poly.restitution(1.5)
        );
    }
}

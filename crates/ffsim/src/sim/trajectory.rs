//! `trajectory.csv`: one row per output time, written and flushed as the run
//! goes, so a run that fails halfway keeps every row computed before.
//!
//! Columns (the header carries the units in each name):
//! `t_s`, chief ECI position/velocity, chief σ_BN, ω_BN (body), mass, then per
//! deputy its Hill-frame ρ, ρ̇ (rotating-frame derivative), σ_BN, ω_BN, mass.
//! Numbers are written in shortest round-trip exponent form (`6.8781363e6`).

use super::snapshot::{BodyState, Snapshot};
use std::fmt::Write as _;
use std::io::{self, Write};

/// The column names for a chief and the named deputies.
pub fn header(deputy_names: &[String]) -> Vec<String> {
    let mut columns = vec!["t_s".to_string()];
    let chief = ["x_eci_m", "y_eci_m", "z_eci_m", "vx_eci_m_s", "vy_eci_m_s", "vz_eci_m_s"];
    columns.extend(chief.iter().map(|c| format!("chief_{c}")));
    columns.extend(body_columns("chief"));
    for name in deputy_names {
        let hill = ["x_hill_m", "y_hill_m", "z_hill_m", "vx_hill_m_s", "vy_hill_m_s", "vz_hill_m_s"];
        columns.extend(hill.iter().map(|c| format!("{name}_{c}")));
        columns.extend(body_columns(name));
    }
    columns
}

fn body_columns(name: &str) -> Vec<String> {
    ["sigma1", "sigma2", "sigma3", "omega_x_rad_s", "omega_y_rad_s", "omega_z_rad_s", "mass_kg"]
        .iter()
        .map(|c| format!("{name}_{c}"))
        .collect()
}

/// Writes the CSV to any sink, flushing after every row.
#[derive(Debug)]
pub struct TrajectoryWriter<W: Write> {
    sink: W,
    line: String,
    rows: usize,
}

impl<W: Write> TrajectoryWriter<W> {
    /// Start a file: writes the header.
    pub fn new(mut sink: W, deputy_names: &[String]) -> io::Result<Self> {
        writeln!(sink, "{}", header(deputy_names).join(","))?;
        sink.flush()?;
        Ok(Self { sink, line: String::with_capacity(1024), rows: 0 })
    }

    /// Append one row and flush it.
    pub fn write(&mut self, snapshot: &Snapshot) -> io::Result<()> {
        self.line.clear();
        let _ = write!(self.line, "{:e}", snapshot.time_s);
        let mut push = |line: &mut String, values: &[f64]| {
            for v in values {
                let _ = write!(line, ",{v:e}");
            }
        };
        push(&mut self.line, snapshot.chief_position_eci.as_slice());
        push(&mut self.line, snapshot.chief_velocity_eci.as_slice());
        push_body(&mut self.line, &snapshot.chief_body, &mut push);
        for deputy in &snapshot.deputies {
            push(&mut self.line, deputy.position_hill.as_slice());
            push(&mut self.line, deputy.velocity_hill.as_slice());
            push_body(&mut self.line, &deputy.body, &mut push);
        }
        self.line.push('\n');
        self.sink.write_all(self.line.as_bytes())?;
        self.sink.flush()?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }
}

fn push_body(line: &mut String, body: &BodyState, push: &mut impl FnMut(&mut String, &[f64])) {
    push(line, body.mrp.as_slice());
    push(line, body.angular_velocity_body.as_slice());
    push(line, &[body.mass_kg]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::snapshot::DeputySnapshot;
    use nalgebra::Vector3;

    #[test]
    fn header_and_rows_have_the_same_width_and_round_trip() {
        let body = BodyState {
            mrp: Vector3::new(0.1, -0.2, 0.3),
            angular_velocity_body: Vector3::new(1e-20, 0.0, 2.5),
            mass_kg: 100.0,
            propellant_kg: 0.0,
        };
        let snapshot = Snapshot {
            time_s: 60.0,
            chief_position_eci: Vector3::new(6_878_136.3, -1.0 / 3.0, 0.0),
            chief_velocity_eci: Vector3::new(0.0, 7612.6, 1.0),
            chief_body: body,
            deputies: vec![DeputySnapshot {
                position_hill: Vector3::new(100.0, 0.0, 50.0),
                velocity_hill: Vector3::zeros(),
                body,
            }],
        };
        let mut writer = TrajectoryWriter::new(Vec::new(), &["d1".to_string()]).unwrap();
        writer.write(&snapshot).unwrap();
        assert_eq!(writer.rows(), 1);
        let text = String::from_utf8(writer.sink).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let names: Vec<&str> = lines[0].split(',').collect();
        let values: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(names.len(), 1 + 13 + 13);
        assert_eq!(values.len(), names.len());
        assert_eq!(names[1], "chief_x_eci_m");
        assert_eq!(names[14], "d1_x_hill_m");
        assert_eq!(values[2], -1.0 / 3.0, "values must round-trip exactly");
        assert_eq!(values[10], 1e-20);
    }
}

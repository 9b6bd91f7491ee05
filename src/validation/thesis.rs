//! The thesis's published numbers that `gearnoise validate` checks, typed in
//! from the seed text (facts, each with its table, figure or section). Mesh
//! harmonics ω̄ = 1..5 in order; the NASA Glenn 28/28 pair at 4875 rpm.

/// Section 2.3 text: 6DOF LTI natural frequencies f_2..f_6, Hz, baseline
/// bearings k_pSx = 23 MN/m, k_pSy = 0.5 k_pSx, k_gSx = k_gSy = 0.3 k_pSx.
pub const MODES_BASELINE_HZ: [f64; 5] = [630.0, 739.0, 954.0, 1215.0, 5097.0];

/// Section 4.6 text: f_2..f_6, Hz, with k_pSx = 460 MN/m (20 × baseline).
pub const MODES_STIFF_HZ: [f64; 5] = [2579.0, 3330.0, 4300.0, 4508.0, 6825.0];

/// Section 2.3 text (Figure 5 discussion): the 1DOF LTI torsional mode, Hz.
pub const MODE_1DOF_HZ: f64 = 3900.0;

/// Table 4: DTE ξ of the 1DOF LTV model, µm (smooth flanks, 22.6 N·m).
pub const DTE_1DOF_UM: [f64; 5] = [2.2, 2.7, 0.2, 0.1, 0.0];

/// Table 4: DTE ξ of the 6DOF LTV model, µm (smooth flanks, 22.6 N·m).
pub const DTE_6DOF_UM: [f64; 5] = [1.8, 1.1, 1.0, 0.2, 0.1];

/// Table A.8, assumed constant Γ (0.4/0.2 Pa/g): L_px, dB re 20 µPa (smooth,
/// 22.6 N·m).
pub const LPX_ASSUMED_DB: [f64; 5] = [109.0, 116.0, 123.0, 114.0, 107.0];

/// Table A.8, assumed constant Γ: L_py, dB re 20 µPa (smooth, 22.6 N·m).
pub const LPY_ASSUMED_DB: [f64; 5] = [88.0, 89.0, 86.0, 78.0, 76.0];

/// Table A.2 (measured Γ): L_px of smooth flanks, dB, at 22.6, 45.2 and
/// 90.4 N·m.
pub const LPX_MEASURED_DB: [(f64, [f64; 5]); 3] = [
    (22.6, [85.0, 107.0, 108.0, 98.0, 86.0]),
    (45.2, [91.0, 112.0, 114.0, 104.0, 92.0]),
    (90.4, [96.0, 118.0, 121.0, 110.0, 98.0]),
];

/// Section 5.2 text: doubling μ_o changes L_px by "no change" (0 dB) and
/// L_py by "approximately 6 dB", at all mesh harmonics.
pub const MU_DOUBLING_DB: (f64, f64) = (0.0, 6.0);

/// Table A.5: net surface displacement Δh at the excited harmonic of the
/// sinusoidal undulations 2π285, 2π567, 2π857 (harmonics 1, 2, 3), µm, with
/// H_p = 1.0 µm.
pub const SINE_DH_UM: [f64; 3] = [1.0, 1.0, 1.0];

/// Table A.7 (assumed Γ, 22.6 N·m, H_p = 1.0 µm): ΔL_px over smooth at the
/// excited harmonic of the sinusoidal undulations 2π285, 2π567, 2π857, dB.
pub const SINE_DLPX_DB: [f64; 3] = [4.0, 8.0, 13.0];

/// The torques of the thesis's load cases, N·m (Sections 4.3, 4.5).
pub const TORQUES_NM: [f64; 3] = [22.6, 45.2, 90.4];

/// One of Tables A.9–A.11: smooth-flank L_px and L_py, dB re 20 µPa, of the
/// 6DOF LTV model at 22.6 N·m with the assumed constant Γ (0.4/0.2 Pa/g), at
/// a speed other than 4875 rpm.
pub struct SpeedTable {
    /// "Table A.9" etc.
    pub table: &'static str,
    pub speed_rpm: f64,
    pub lpx_db: [f64; 5],
    pub lpy_db: [f64; 5],
}

/// Tables A.9 (2604 rpm), A.10 (2044 rpm) and A.11 (3857 rpm), assumed Γ,
/// smooth flanks (H_p = 0), 22.6 N·m; printed as L_px (L_py).
pub const SPEED_TABLES: [SpeedTable; 3] = [
    SpeedTable {
        table: "Table A.9",
        speed_rpm: 2604.0,
        lpx_db: [104.0, 95.0, 110.0, 116.0, 112.0],
        lpy_db: [95.0, 91.0, 87.0, 73.0, 63.0],
    },
    SpeedTable {
        table: "Table A.10",
        speed_rpm: 2044.0,
        lpx_db: [77.0, 91.0, 104.0, 106.0, 109.0],
        lpy_db: [107.0, 92.0, 86.0, 73.0, 69.0],
    },
    SpeedTable {
        table: "Table A.11",
        speed_rpm: 3857.0,
        lpx_db: [105.0, 107.0, 116.0, 125.0, 116.0],
        lpy_db: [89.0, 89.0, 85.0, 75.0, 73.0],
    },
];

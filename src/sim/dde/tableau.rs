//! The Dormand-Prince 5(4) coefficients (Hairer, Norsett, Wanner, Solving ODEs I, table
//! II.5.2) and those of its continuous extension (`CONTD5` of `DOPRI5`).

/// Nodes c_2..c_7 (c_1 = 0; c_6 = c_7 = 1).
pub const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];

/// Rows a_2..a_7 of the Butcher matrix (a_7 are the 5th-order weights b).
pub const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Error weights e = b - b_hat (b_hat the embedded 4th-order weights), for k_1..k_7.
pub const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Weights d of the dense-output coefficient r_5 = h sum_j d_j k_j.
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// The 4th-order continuous extension at theta in [0, 1] from its coefficients
/// r_1 = y_n, r_2 = y_{n+1} - y_n, r_3 = h k_1 - r_2, r_4 = r_2 - h k_7 - r_3, r_5:
/// y(t_n + theta h) = r_1 + theta (r_2 + (1 - theta) (r_3 + theta (r_4 + (1 - theta) r_5))).
#[inline]
pub fn dense_eval(theta: f64, r: [f64; 5]) -> f64 {
    let eta = 1.0 - theta;
    r[0] + theta * (r[1] + eta * (r[2] + theta * (r[3] + eta * r[4])))
}

/// The coefficients r_1..r_5 of one component from the step data.
#[inline]
pub fn dense_coefficients(h: f64, y_prev: f64, y: f64, k: [f64; 7]) -> [f64; 5] {
    let r2 = y - y_prev;
    let r3 = h * k[0] - r2;
    let r4 = r2 - h * k[6] - r3;
    let r5 =
        h * (D[0] * k[0] + D[2] * k[2] + D[3] * k[3] + D[4] * k[4] + D[5] * k[5] + D[6] * k[6]);
    [y_prev, r2, r3, r4, r5]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_consistent() {
        // Rows of A sum to c; the error weights and the dense weights d sum to 0 (both
        // annihilate a constant k, so a linear solution is reproduced exactly).
        for (row, c) in A.iter().zip(C) {
            assert!((row.iter().sum::<f64>() - c).abs() < 1e-14);
        }
        assert!(E.iter().sum::<f64>().abs() < 1e-15);
        assert!(D.iter().sum::<f64>().abs() < 1e-14);
    }

    #[test]
    fn dense_output_reproduces_a_quartic_solution() {
        // y' = 4 t^3 with y = t^4: the stages are exact, the 4th-order continuous extension
        // reproduces polynomials of degree 4 up to rounding.
        let h = 0.5;
        let k: [f64; 7] = std::array::from_fn(|j| 4.0 * (C[j] * h).powi(3));
        let r = dense_coefficients(h, 0.0, h.powi(4), k);
        for q in 0..=10 {
            let theta = q as f64 / 10.0;
            let exact = (theta * h).powi(4);
            assert!(
                (dense_eval(theta, r) - exact).abs() < 1e-14,
                "theta {theta}"
            );
        }
    }
}

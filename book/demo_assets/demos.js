/*
 * The book's demos on the static site, where no Python runs.
 *
 * book/demos/ writes each demo as <figure class="rot-demo"> holding a JSON
 * block: its controls and tables of rotation matrices that rotlib computed
 * for every value on the controls' grids.  This script builds the controls,
 * and on every change looks the matrices up, multiplies them the way the
 * chapter composes rotations, and redraws the picture and the printed values.
 * Each SCENES entry is the twin of a scene function in book/demos/; tests/site
 * checks in a browser that both print the same numbers.
 *
 * The picture is SVG, one per panel, a 3-D panel an orthographic view that a
 * mouse drag or the demo's own buttons turn.  A few hundred lines and labels
 * take milliseconds to draw, on the main thread, at any CPU speed, with no
 * WebGL: a demo is usable as soon as the page has loaded (a WebGL
 * library spent seconds in single tasks evaluating itself and creating each
 * 3-D scene; see benchmarks/bench_site.py).  Without JavaScript, and in print,
 * the figure's static image and its starting values stay.
 */
(function () {
  "use strict";

  // --- small linear algebra on the tables (no rotation is computed here) -----------------

  function matmul(A, B) {
    return A.map((row) => B[0].map((_, j) => row.reduce((sum, a, k) => sum + a * B[k][j], 0)));
  }
  function apply(M, v) {
    return M.map((row) => row.reduce((sum, a, k) => sum + a * v[k], 0));
  }
  function column(M, j) {
    return M.map((row) => row[j]);
  }
  function scale(v, s) {
    return v.map((x) => x * s);
  }
  function identity(n) {
    return Array.from({ length: n }, (_, i) => Array.from({ length: n }, (_, j) => (i === j ? 1 : 0)));
  }
  function cross(u, v) {
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  }
  function norm(v) {
    return Math.hypot(...v);
  }
  function dot(u, v) {
    return u.reduce((sum, a, k) => sum + a * v[k], 0);
  }
  function maxAbsDifference(A, B) {
    return Math.max(...A.flatMap((row, i) => row.map((a, j) => Math.abs(a - B[i][j]))));
  }
  // Angle in degrees between the lines along u and v (0 to 90), as demos._line_angle.
  function lineAngle(u, v) {
    return (Math.atan2(norm(cross(u, v)), Math.abs(dot(u, v))) * 180) / Math.PI;
  }

  const ARC_RADII = [0.3, 0.45, 0.6]; // demos.ARC_RADII
  const GHOST = 0.7; // demos.GHOST: length of the frames between turns
  const NAMES = ["α", "β", "γ"]; // demos/euler.py: NAMES
  const STAGE_NAMES = ["a", "b'", "b''", "b"]; // demos/euler.py: STAGE_NAMES

  // Grid position of a slider value, and the positions swept from 0 to it.
  function index(control, value) {
    const i = control.values.findIndex((v) => Math.abs(v - value) < 1e-9);
    if (i < 0) throw new Error(`${control.name}: ${value} is not on the grid`);
    return i;
  }
  function sweep(control, value) {
    const from = index(control, 0);
    const to = index(control, value);
    const step = to >= from ? 1 : -1;
    const positions = [];
    for (let i = from; i !== to + step; i += step) positions.push(i);
    return positions;
  }
  function arcLine(points, label) {
    return { points: points, label: label, style: "arc" };
  }
  // The text a choice shows for ``value`` (the Python side's option text).
  function specsText(control, value) {
    return control.options.find(([option]) => option === value)[1];
  }
  function g(x) {
    return String(Number(x.toFixed(6)));
  }

  // Chapter 8 (demos/angular_velocity.py): a transpose, the hat map [v] (rotlib.skew, the
  // arrangement of v's entries, MR (3.30)), and a value's place in a table of angles.
  function transpose(M) {
    return M[0].map((_, j) => M.map((row) => row[j]));
  }
  function skew([x, y, z]) {
    return [[0, -z, y], [z, 0, -x], [-y, x, 0]];
  }
  function angleIndex(angles, value) {
    const i = angles.findIndex((a) => Math.abs(a - value) < 1e-6);
    if (i < 0) throw new Error(`${value}° is not in the table of angles`);
    return i;
  }

  // --- the scenes: state -> {panels, rows, summary}, as in demos.py ----------------------

  const SCENES = {
    euler(data, state, controls) {
      const seq = state.seq;
      const body = seq === seq.toUpperCase();
      // Body axes turn by alpha, beta, gamma; fixed axes by gamma first (demos/euler.py).
      const names = body ? NAMES : NAMES.slice().reverse();
      const named = { "α": state.alpha, "β": state.beta, "γ": state.gamma };
      const angles = names.map((name) => named[name]);
      const shown = Number(state.step);
      const turns = data.tables.turns;
      const grid = controls.alpha;
      const I = identity(3);
      const stages = [I];
      const arcs = [];
      for (let k = 0; k < 3; k++) {
        const letter = seq[k].toLowerCase();
        const a = "xyz".indexOf(letter);
        const table = turns[letter];
        const turn = table[index(grid, angles[k])];
        const before = stages[k];
        // A body turn is about an axis of the frame before it; a fixed turn about the fixed axis.
        const frame = body ? before : I;
        if (k < shown) {
          arcs.push(arcLine(sweep(grid, angles[k]).map((i) =>
            scale(apply(frame, column(table[i], (a + 1) % 3)), ARC_RADII[k])), names[k]));
        }
        stages.push(body ? matmul(before, turn) : matmul(turn, before));
      }
      const name = shown > 0 && shown < 3 ? STAGE_NAMES[shown] : "b";
      const frames = [[I, "a", true, 1]];
      for (let k = 1; k < shown; k++) frames.push([stages[k], STAGE_NAMES[k], true, GHOST]);
      frames.push([stages[shown], name, false, 1]);
      const [words, turnWords, product] = data.tables.descriptions[seq];
      const rows = [["sequence", "text", `${seq}: ${turnWords}`],
        ["α, β, γ", "angles", [state.alpha, state.beta, state.gamma]],
        [`R = ${product} =`, "matrix", stages[3]]];
      const stepText = specsText(controls.step, state.step);
      if (shown < 3) rows.splice(2, 0, [`shown: ${stepText}, ${data.tables.partial[seq][shown]} =`, "matrix", stages[shown]]);
      const degrees = NAMES.map((n) => `${n} = ${g(named[n])}°`).join(", ");
      const done = shown === 3 ? "all three turns" : shown === 0 ? "no turn yet"
        : `the first ${shown === 1 ? "turn" : "two turns"}`;
      return {
        panels: [{
          title: `${seq}: ${degrees}` + (shown < 3 ? ` (${shown} of 3 turns)` : ""), dims: 3, limit: 1.2,
          frames: frames, vectors: [], lines: arcs,
        }],
        rows: rows,
        summary: `${seq}, ${degrees}, ${words}: the frame after ${done}.`,
      };
    },

    gimbal(data, state, controls) {
      const t = data.tables;
      const i = index(controls.alpha, state.alpha);
      const j = index(controls.beta, state.beta);
      const k = index(controls.gamma, state.gamma);
      const afterTwo = matmul(t.z[i], t.y[j]);
      const R = matmul(afterTwo, t.x[k]);
      const stages = [identity(3), t.z[i], afterTwo, R];
      const shown = Number(state.step);
      const first = [0, 0, 1];
      const second = column(t.z[i], 1);
      const third = column(afterTwo, 0);
      const between = lineAngle(first, third);
      // rotlib's answer: away from the lock each angle comes back (wrapped to rotlib's range)
      // whatever the others are; at the lock, the triple stored for it.
      const lock = t.locked[String(j)];
      const recovered = lock ? lock[i][k] : [t.alpha[i], t.beta[j], t.gamma[k]];
      const locked = Boolean(lock);
      const span = (v) => [scale(v, 1.25), scale(v, -1.25)]; // labelled at the negative end
      const rows = [["α, β, γ (Z-Y-X Euler)", "angles", [state.alpha, state.beta, state.gamma]],
        ["γ − α and γ + α", "angles", [state.gamma - state.alpha, state.gamma + state.alpha]],
        ["angle between the 1st and 3rd axes", "angle", between],
        ["rotlib recovers α, β, γ", "angles", recovered],
        ["gimbal lock (rotlib.is_gimbal_locked)", "text", locked ? "yes" : "no"],
        ["R =", "matrix", R]];
      let title = `α = ${g(state.alpha)}°, β = ${g(state.beta)}°, γ = ${g(state.gamma)}°`;
      const stepText = specsText(controls.step, state.step);
      if (shown < 3) {
        // The step-through: the frame after the first turns, and their product, above R.
        rows.splice(rows.length - 1, 0, [`shown: ${stepText}, ${t.partial[shown]} =`, "matrix", stages[shown]]);
        title += ` (${shown} of 3 turns)`;
      }
      const name = shown > 0 && shown < 3 ? STAGE_NAMES[shown] : "b";
      return {
        panels: [{
          title, dims: 3, limit: 1.3,
          frames: [[identity(3), "a", true, 1], [stages[shown], name, false, 1]], vectors: [],
          lines: [{ points: span(first), label: "1st axis z_a", style: "axis" },
            { points: span(second), label: "2nd axis y_b′", style: "guide" },
            { points: span(third), label: "3rd axis x_b″", style: "highlight" }],
        }],
        rows,
        summary: `Z-Y-X Euler angles ${g(state.alpha)}°, ${g(state.beta)}°, ${g(state.gamma)}°` +
          (shown < 3 ? `, ${stepText}` : "") + `: the 1st and 3rd ` +
          `rotation axes are ${between.toFixed(1)}° apart${locked ? ", on one line: gimbal lock" : ""}.`,
      };
    },

    axes_points(data, state, controls) {
      const t = data.tables;
      const theta = state.theta;
      const i = index(controls.theta, theta);
      const p = t.point;
      const R2 = t.planar[i];
      const pB = apply(t.passive[i], p);
      const pTurned = apply(t.active[i], p);
      const pBack = apply(t.active[index(controls.theta, -theta)], p);
      const p2 = p.slice(0, 2);
      const guides = [0, 1].map((k) => ({
        points: [p2, scale(column(R2, k), pB[k])], label: formatNumber(pB[k]), style: "guide",
      }));
      const path = sweep(controls.theta, theta).map((n) => apply(t.planar[n], p2));
      return {
        panels: [
          { title: `axes turned ${g(theta)}°: p_b = R_Z(θ)ᵀ p_a`, dims: 2, limit: 4.2,
            frames: [[identity(2), "a", true, 3], [R2, "b", false, 3]], vectors: [[p2, "p", false]], lines: guides },
          { title: `point turned ${g(theta)}°: p′ = R_Z(θ) p`, dims: 2, limit: 4.2,
            frames: [[identity(2), "a", true, 3]],
            vectors: [[p2, "p", true], [pTurned.slice(0, 2), "p′", false]], lines: [arcLine(path, "")] },
        ],
        rows: [["p_a", "vector", p],
          [`p_b = R_Z(${g(theta)}°)ᵀ p_a (FR's [T_z])`, "vector", pB],
          [`p′ = R_Z(${g(theta)}°) p_a`, "vector", pTurned],
          [`R_Z(${g(-theta)}°) p_a (= p_b)`, "vector", pBack]],
        summary: `Axes turned ${g(theta)}°: p = (2, 3) has b coordinates (${formatNumber(pB[0])}, ` +
          `${formatNumber(pB[1])}); point turned ${g(theta)}°: p′ = (${formatNumber(pTurned[0])}, ${formatNumber(pTurned[1])}).`,
      };
    },

    fixed_body(data, state, controls) {
      const turns = data.tables.turns;
      const grid = controls.first;
      const a1 = "xyz".indexOf(state.first_axis);
      const a2 = "xyz".indexOf(state.second_axis);
      const R1 = turns[state.first_axis][index(grid, state.first)];
      const R2 = turns[state.second_axis][index(grid, state.second)];
      const fixed = matmul(R2, R1);
      const body = matmul(R1, R2);
      const I = identity(3);
      const arc = (frame, table, a, angle, radius, label) => arcLine(sweep(grid, angle).map((i) =>
        scale(apply(frame, column(table[i], (a + 1) % 3)), radius)), label);
      const firstArc = arc(I, turns[state.first_axis], a1, state.first, ARC_RADII[0], "α");
      const panels = [
        [`fixed axes: R₂R₁ (2nd turn about ${state.second_axis}_s)`, "b'", fixed, I],
        [`body axes: R₁R₂ (2nd turn about ${state.second_axis}_1)`, "b''", body, R1],
      ].map(([title, name, M, frame]) => ({
        title: title, dims: 3, limit: 1.2,
        frames: [[I, "s", true, 1], [R1, "1", true, GHOST], [M, name, false, 1]], vectors: [],
        lines: [firstArc, arc(frame, turns[state.second_axis], a2, state.second, ARC_RADII[2], "β")],
      }));
      // Grid angles are 5° apart: two different products differ by far more than 1e-6.
      const same = maxAbsDifference(fixed, body) < 1e-6;
      return {
        panels: panels,
        rows: [["the two turns", "text", `R₁ = R_${state.first_axis.toUpperCase()}(α), α = ${g(state.first)}°, ` +
          `then R₂ = R_${state.second_axis.toUpperCase()}(β), β = ${g(state.second)}°`],
          ["about the fixed axes: R₂R₁ =", "matrix", fixed],
          ["about the body axes: R₁R₂ =", "matrix", body],
          ["the same orientation?", "text", same ? "yes" : "no"]],
        summary: `${g(state.first)}° about ${state.first_axis}, then ${g(state.second)}° about ` +
          `${state.second_axis}: about the fixed axes (left) and about the body axes (right).`,
      };
    },

    axis_angle(data, state, controls) {
      const t = data.tables.axes[state.axis];
      const theta = state.theta;
      const R = t.matrices[index(controls.theta, theta)];
      const k = t.axis;
      const path = sweep(controls.theta, theta);
      const tips = [0, 1, 2].map((j) => ({
        points: path.map((i) => column(t.matrices[i], j)), label: "", style: "guide",
      }));
      const cosTheta = Math.cos((theta * Math.PI) / 180);
      const trace = R[0][0] + R[1][1] + R[2][2];
      return {
        panels: [{
          title: `θ = ${g(theta)}° about ${state.axisText}`, dims: 3, limit: 1.3,
          frames: [[identity(3), "s", true, 1], [R, "b", false, 1]], vectors: [[scale(k, 1.25), "k̂", false]],
          lines: [arcLine(path.map((i) => scale(apply(t.matrices[i], t.start), 0.45)), "θ"),
            { points: [scale(k, -1.3), scale(k, 1.3)], label: "", style: "axis" }].concat(tips),
        }],
        rows: [["axis k̂", "vector", k], ["angle θ", "angle", theta],
          ["R = I + sin θ [k̂] + (1 − cos θ) [k̂]² =", "matrix", R],
          ["(trace R − 1) / 2 = cos θ", "vector", [(trace - 1) / 2, cosTheta]],
          ["R k̂ (= k̂: the axis does not move)", "vector", apply(R, k)]],
        summary: `Frame b is frame s turned ${g(theta)}° about the axis ${state.axisText}.`,
      };
    },

    // book/demos/quaternions.py: the double cover, then the product in both orders.
    double_cover(data, state, controls) {
      const t = data.tables.by_axis[state.axis];
      const theta = state.theta;
      const i = index(controls.theta, theta);
      const q = t.quaternions[i];
      const R = t.matrices[i];
      const canonical = t.canonical[i];
      const point = t.plane[i];
      const path = sweep(controls.theta, theta);
      const k = t.axis;
      // On the grid, q and −q differ by far more than the tables' rounding.
      const isQ = canonical.every((c, n) => Math.abs(c - q[n]) < 1e-6);
      return {
        panels: [
          { title: `R(q) = R(−q): ${g(theta)}° about ${state.axisText}`, dims: 3, limit: 1.3,
            frames: [[identity(3), "s", true, 1], [R, "b", false, 1]], vectors: [[scale(k, 1.25), "k̂", false]],
            lines: [{ points: [scale(k, -1.3), scale(k, 1.3)], label: "", style: "axis" }].concat(
              [0, 1, 2].map((j) => ({ points: path.map((n) => column(t.matrices[n], j)), label: "", style: "guide" }))) },
          { title: "q and −q: the angle θ/2 on a circle", dims: 2, limit: 1.3, frames: [],
            vectors: [[point, "q", false], [scale(point, -1), "−q", true]],
            lines: [{ points: data.tables.circle, label: "", style: "guide" },
              { points: [[-1.2, 0], [1.2, 0]], label: "w", style: "guide" },
              { points: [[0, -1.2], [0, 1.2]], label: "k̂·(x, y, z)", style: "guide" },
              arcLine(path.map((n) => t.plane[n]), "θ/2")] },
        ],
        rows: [["θ (the turn about k̂)", "angle", theta],
          ["q = (cos θ/2, sin θ/2 k̂)", "vector", q],
          ["−q", "vector", scale(q, -1)],
          ["R(q) =", "matrix", R],
          ["R(−q) =", "matrix", t.minus[i]],
          ["rotlib.matrix_to_quat(R), w ≥ 0", "vector", canonical],
          ["which is", "text", isQ ? "q" : "−q"]],
        summary: `q of ${g(theta)}° about ${state.axisText} is at the angle ${g(theta / 2)}° on the circle, ` +
          `and q and −q give the same frame b.`,
      };
    },

    quat_product(data, state, controls) {
      const axes = data.tables.by_axis;
      // The Hamilton product, scalar first (rotlib.quat_multiply).
      const hamilton = ([pw, px, py, pz], [qw, qx, qy, qz]) => [
        pw * qw - px * qx - py * qy - pz * qz, pw * qx + qw * px + py * qz - pz * qy,
        pw * qy + qw * py + pz * qx - px * qz, pw * qz + qw * pz + px * qy - py * qx];
      const i = index(controls.first, state.first);
      const j = index(controls.second, state.second);
      const [q1, R1] = [axes[state.first_axis].quaternions[i], axes[state.first_axis].matrices[i]];
      const [q2, R2] = [axes[state.second_axis].quaternions[j], axes[state.second_axis].matrices[j]];
      const R12 = matmul(R1, R2);
      const R21 = matmul(R2, R1);
      const I = identity(3);
      // Grid angles are 10° apart: two different products differ by far more than 1e-6.
      const same = maxAbsDifference(R12, R21) < 1e-6;
      const first = `${g(state.first)}° about ${state.first_axisText}`;
      const second = `${g(state.second)}° about ${state.second_axisText}`;
      return {
        panels: [
          { title: "q₁ ⊗ q₂: q₂ first, then q₁", dims: 3, limit: 1.2, vectors: [], lines: [],
            frames: [[I, "s", true, 1], [R2, "2", true, GHOST], [R12, "b", false, 1]] },
          { title: "q₂ ⊗ q₁: q₁ first, then q₂", dims: 3, limit: 1.2, vectors: [], lines: [],
            frames: [[I, "s", true, 1], [R1, "1", true, GHOST], [R21, "c", false, 1]] },
        ],
        rows: [[`q₁: ${first}`, "vector", q1], [`q₂: ${second}`, "vector", q2],
          ["q₁ ⊗ q₂", "vector", hamilton(q1, q2)],
          ["R(q₁ ⊗ q₂) = R(q₁) R(q₂) =", "matrix", R12],
          ["q₂ ⊗ q₁", "vector", hamilton(q2, q1)],
          ["R(q₂ ⊗ q₁) = R(q₂) R(q₁) =", "matrix", R21],
          ["the same orientation?", "text", same ? "yes" : "no"]],
        summary: `q₁ ${first} and q₂ ${second}: q₁ ⊗ q₂ gives frame b, q₂ ⊗ q₁ frame c` +
          `${same ? ", the same orientation" : ""}.`,
      };
    },

    // demos/interpolation.py: slerp, nlerp and the Euler path from R₀ = I to a preset R₁,
    // each a panel with the frame at t and the traces of its axis tips over the whole path.
    interpolation(data, state, controls) {
      const t = data.tables.ends[state.end];
      const methods = data.tables.methods;
      const i = index(controls.t, state.t);
      const I = identity(3);
      const panels = methods.map((m) => ({
        title: `${m} at t = ${g(state.t)}`, dims: 3, limit: 1.2,
        frames: [[I, "0", true, 1], [t.end, "1", true, GHOST], [t.matrices[m][i], "t", false, 1]],
        vectors: [],
        lines: [0, 1, 2].map((j) => ({
          points: t.matrices[m].map((R) => column(R, j)), label: "", style: "guide",
        })),
      }));
      return {
        panels: panels,
        rows: [["R₁: Z-Y-X (α, β, γ)", "angles", t.euler],
          ["θ = angle of R₀ᵀR₁ (the geodesic's length)", "angle", t.theta],
          ["t", "text", g(state.t)],
          ["angle from R₀: slerp, nlerp, Euler", "angles", t.angles[i]],
          ["angular speed (per unit t): slerp, nlerp, Euler", "angles", t.speeds[i]],
          ["path length: slerp, nlerp, Euler", "angles", t.lengths]].concat(
          methods.map((m) => [`${m} R(t) =`, "matrix", t.matrices[m][i]])),
        summary: `t = ${g(state.t)} towards ${state.endText}: slerp has turned ` +
          `${t.angles[i][0].toFixed(1)}°, nlerp ${t.angles[i][1].toFixed(1)}°, the Euler path ` +
          `${t.angles[i][2].toFixed(1)}° of θ = ${t.theta.toFixed(1)}°.`,
      };
    },

    // demos/exponential.py: r = θω̂, R = exp([r]) and rotlib's log R, both from the tables.
    exponential(data, state, controls) {
      const t = data.tables.axes[state.axis];
      const theta = state.theta;
      const i = index(controls.theta, theta);
      const R = t.matrices[i];
      const log = t.logs[i];
      const k = t.axis;
      const r = scale(k, (theta * Math.PI) / 180);
      const path = sweep(controls.theta, theta);
      const same = Math.max(...log.map((x, j) => Math.abs(x - r[j]))) < 1e-6; // one arrow below π
      const branch = theta < 180 ? "r itself: θ < π"
        : theta === 180 ? "±r: at θ = π both name R (rotlib: largest component positive)"
          : theta === 360 ? "0: a whole turn is the identity"
            : "r − 2πω̂: length 2π − θ, along −ω̂ (the antipode side)";
      const ball = data.tables.ball.map((points) => ({ points: points, label: "", style: "guide" }));
      return {
        panels: [{
          title: `R = exp([r]), θ = ${g(theta)}°`, dims: 3, limit: 1.3,
          frames: [[identity(3), "s", true, 1], [R, "b", false, 1]], vectors: [[scale(k, 1.25), "ω̂", false]],
          lines: [arcLine(path.map((n) => scale(apply(t.matrices[n], t.start), 0.45)), "θ"),
            { points: [scale(k, -1.3), scale(k, 1.3)], label: "", style: "axis" }],
        }, {
          title: "r and log R, in units of π", dims: 3, limit: 1.45,
          frames: [], vectors: same ? [[scale(log, 1 / Math.PI), "log R = r", false]]
            : [[scale(r, 1 / Math.PI), "r", true], [scale(log, 1 / Math.PI), "log R", false]],
          lines: ball.concat([{ points: [scale(k, -1), k], label: "", style: "guide" }]),
        }],
        rows: [["rotation vector r = θω̂, in rad", "vector", r], ["θ = ‖r‖", "angle", theta],
          ["R = exp([r]) =", "matrix", R], ["log R = rl.matrix_to_rotvec(R), in rad", "vector", log],
          ["‖log R‖", "angle", (norm(log) * 180) / Math.PI], ["log R is", "text", branch]],
        summary: `Frame b is exp([r]) for r = ${g(theta)}° about ${state.axisText}, and log R has ` +
          `length ${g(Number(((norm(log) * 180) / Math.PI).toFixed(1)))}°.`,
      };
    },

    // Chapter 8: a spin at constant ω from R(0), drawn in {s} and in {b} (demos/angular_velocity.py).
    angular_velocity(data, state, controls) {
      const t = data.tables;
      const turns = t.spins[state.axis];
      const body = state.held === "body";
      // exp([k̂] |ω| t) from the table; constant ω_b post-multiplies R(0), constant ω_s pre-multiplies.
      const spin = (time) => {
        const turn = turns.matrices[angleIndex(t.angles, state.rate * time)];
        return body ? matmul(t.start, turn) : matmul(turn, t.start);
      };
      const R = spin(state.t);
      const omega = scale(turns.axis, state.rate);
      const omegaB = body ? omega : apply(transpose(R), omega);
      const omegaS = apply(R, omegaB);
      const Rdot = matmul(skew(scale(omegaS, Math.PI / 180)), R);
      const path = sweep(controls.t, state.t).map((n) => spin(controls.t.values[n]));
      const tips = (matrices) => [0, 1, 2].map((j) => ({
        points: matrices.map((M) => column(M, j)), label: "", style: "guide",
      }));
      const arrow = 1.2 / 90; // demos/angular_velocity.py: ARROW_PER_DEG_S
      return {
        panels: [
          { title: "in {s}: ω_s, and {b} turning", dims: 3, limit: 1.3,
            frames: [[identity(3), "s", true, 1], [R, "b", false, 1]],
            vectors: [[scale(omegaS, arrow), "ω_s", false]], lines: tips(path) },
          { title: "in {b}: ω_b, and {s} turning back", dims: 3, limit: 1.3,
            frames: [[identity(3), "b", false, 1], [transpose(R), "s", true, 1]],
            vectors: [[scale(omegaB, arrow), "ω_b", false]], lines: tips(path.map(transpose)) },
        ],
        rows: [["ω held constant in", "text", state.heldText],
          ["ω_b (°/s, in {b})", "vector", omegaB],
          ["ω_s = R ω_b (°/s, in {s})", "vector", omegaS],
          ["angle turned |ω| t", "angle", state.rate * state.t],
          ["R(t) =", "matrix", R],
          ["Ṙ = [ω_s] R = R [ω_b] (1/s) =", "matrix", Rdot]],
        summary: `Spin at ${g(state.rate)}°/s about ${state.axisText}, ω constant in ${state.held} ` +
          `coordinates, after ${g(state.t)} s: turned ${g(state.rate * state.t)}°.`,
      };
    },

    // Chapter 8: the Z-Y-X rates E_b(β, γ)⁻¹ ω_b for a gyro's reading (demos/angular_velocity.py).
    euler_rates(data, state, controls) {
      const t = data.tables;
      const i = index(controls.alpha, state.alpha);
      const j = index(controls.beta, state.beta);
      const k = index(controls.gamma, state.gamma);
      const omegaB = t.gyro[state.gyro];
      const R = matmul(matmul(t.z[i], t.y[j]), t.x[k]);
      // E_b(α, β, γ) = R_X(γ)ᵀ E_b(0, β, 0), so E_b⁻¹ ω_b = E_b(0, β, 0)⁻¹ R_X(γ) ω_b.
      const E = matmul(transpose(t.x[k]), t.rate[j]);
      const inverse = t.inverse[j];
      const span = (v) => [scale(v, -1.25), scale(v, 1.25)];
      const angles = `${g(state.alpha)}°, ${g(state.beta)}°, ${g(state.gamma)}°`;
      const rows = [["ω_b = (p, q, r), °/s", "vector", omegaB],
        ["α, β, γ (Z-Y-X)", "angles", [state.alpha, state.beta, state.gamma]],
        ["E_b(β, γ) =", "matrix", E],
        ["det E_b = −cos β", "vector", [t.det[j]]]];
      let said = "no Euler rates exist there: gimbal lock";
      if (inverse) {
        const rates = apply(inverse, apply(t.x[k], omegaB));
        const largest = Math.max(...rates.map(Math.abs)) / norm(omegaB);
        rows.push(["α̇, β̇, γ̇ = E_b⁻¹ ω_b (°/s)", "vector", rates], ["largest rate / |ω|", "vector", [largest]]);
        said = `the largest Euler rate is ${largest.toFixed(1)} times |ω|`;
      } else {
        rows.push(["α̇, β̇, γ̇ = E_b⁻¹ ω_b", "text", "none: E_b is singular at β = ±90° (gimbal lock)"]);
      }
      return {
        panels: [{
          title: `α = ${g(state.alpha)}°, β = ${g(state.beta)}°, γ = ${g(state.gamma)}°`, dims: 3, limit: 1.3,
          frames: [[identity(3), "s", true, 1], [R, "b", false, 1]],
          vectors: [[scale(apply(R, omegaB), 0.125), "ω", false]], // demos: GYRO_ARROW
          lines: [{ points: span([0, 0, 1]), label: "α̇ about z_s", style: "axis" },
            { points: span(column(t.z[i], 1)), label: "β̇ about y′", style: "guide" },
            { points: span(column(R, 0)), label: "γ̇ about x_b", style: "highlight" }],
        }],
        rows: rows,
        summary: `Z-Y-X angles ${angles} with body rates ${state.gyroText}: ${said}.`,
      };
    },
  };

  // --- printed values: the same HTML as demos.rows_html -----------------------------------

  function escapeHtml(text) {
    return String(text).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;")
      .replace(/"/g, "&quot;").replace(/'/g, "&#x27;");
  }
  function formatNumber(x) {
    const text = x.toFixed(3);
    return text === "-0.000" ? "0.000" : text;
  }
  function formatAngle(x) {
    const text = x.toFixed(1);
    return (text === "-0.0" ? "0.0" : text) + "°";
  }
  function formatValue(kind, value) {
    switch (kind) {
      case "matrix":
        return '<table class="rot-demo-matrix">' + value.map((row) =>
          "<tr>" + row.map((x) => `<td>${formatNumber(x)}</td>`).join("") + "</tr>").join("") + "</table>";
      case "vector":
        return "(" + value.map(formatNumber).join(", ") + ")";
      case "angles":
        return "(" + value.map(formatAngle).join(", ") + ")";
      case "angle":
        return formatAngle(value);
      case "text":
        return escapeHtml(value);
      default:
        throw new Error(`unknown value kind ${kind}`);
    }
  }
  function rowsHtml(rows) {
    return '<table class="rot-demo-rows"><tbody>' + rows.map(([label, kind, value]) =>
      `<tr><th scope="row">${escapeHtml(label)}</th><td>${formatValue(kind, value)}</td></tr>`).join("") +
      "</tbody></table>";
  }

  // --- colours: every label at least 4.5:1 on the page's background (WCAG 1.4.3) ----------

  function rgb(colour) {
    const probe = document.createElement("span");
    probe.style.color = colour;
    document.body.appendChild(probe);
    const parts = getComputedStyle(probe).color.match(/[\d.]+/g).map(Number);
    probe.remove();
    return parts;
  }
  function luminance([r, g, b]) {
    const linear = (c) => (c <= 10.31475 ? c / 3294.6 : ((c / 255 + 0.055) / 1.055) ** 2.4);
    return 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
  }
  function contrast(a, b) {
    const [hi, lo] = [luminance(a), luminance(b)].sort((x, y) => y - x);
    return (hi + 0.05) / (lo + 0.05);
  }
  // ``colour`` mixed towards black or white (whichever stands out more on ``background``)
  // just enough to be read on it.
  function readable(colour, background, target) {
    const c = rgb(colour);
    const towards = contrast([0, 0, 0], background) > contrast([255, 255, 255], background)
      ? [0, 0, 0] : [255, 255, 255];
    for (let t = 0; t <= 1; t += 0.05) {
      const mixed = c.map((v, i) => Math.round(v + (towards[i] - v) * t));
      if (contrast(mixed, background) >= target) return `rgb(${mixed.join(",")})`;
    }
    return `rgb(${towards.join(",")})`;
  }
  function pageBackground(root) {
    for (let el = root; el; el = el.parentElement) {
      const parts = getComputedStyle(el).backgroundColor.match(/[\d.]+/g).map(Number);
      if (parts.length < 4 || parts[3] > 0) return parts.slice(0, 3);
    }
    return [255, 255, 255];
  }
  // Colours of one redraw, for the current light or dark mode.  Text reaches 4.6:1; lines,
  // which WCAG asks 3:1 of (1.4.11), keep the figures' colours where they reach it.
  function palette(root, colours) {
    const background = pageBackground(root);
    const text = getComputedStyle(root).color;
    const muted = readable("#767676", background, 4.6);
    const line = (c) => (contrast(rgb(c), background) >= 3 ? c : readable(c, background, 3));
    return {
      text: text, muted: muted, grid: "rgba(128,128,128,0.3)",
      axes: colours.axes.map(line), axisText: colours.axes.map((c) => readable(c, background, 4.6)),
      point: line(colours.point), pointText: readable(colours.point, background, 4.6),
      axisLine: readable("#303030", background, 4.6), guide: readable("#5a5a5a", background, 3),
    };
  }

  // --- drawing: each panel an SVG; a 3-D panel is an orthographic view --------------------

  // A panel's drawing square, in viewBox units: its width on the screen, from MIN_SIZE to
  // SIZE, so that labels keep their size on a phone instead of shrinking with the drawing.
  const SIZE = 400;
  const MIN_SIZE = 260;
  const TITLE = 30; // the band above it that holds the panel's title
  const HOME = { x: 1.15, y: 0.8, z: 0.6 }; // about matplotlib's view (22°, 35°)

  function label(name) {
    return name.replace(/''/g, "″").replace(/'/g, "′");
  }
  // SVG text for a label, the letters after "_" set as a subscript ("x_b′", "R_Z(θ)").
  function svgText(text) {
    return String(text).split(/_([A-Za-z0-9′″]+)/).map((part, k) => {
      if (k % 2) return `<tspan dy="0.3em" font-size="75%">${escapeHtml(part)}</tspan>`;
      return k && part ? `<tspan dy="-0.3em">${escapeHtml(part)}</tspan>` : escapeHtml(part);
    }).join("");
  }
  function normalise(v) {
    return scale(v, 1 / norm(v));
  }

  // The view from ``eye`` (the camera's position, looking at the origin, z up): screen
  // position and depth (towards the viewer) of a point.
  function projector(panel, eye, size) {
    const c = size / 2;
    if (panel.dims === 2) {
      const s = (0.97 * c) / panel.limit;
      return (p) => [c + s * p[0], TITLE + c - s * p[1], 0];
    }
    const back = normalise([eye.x, eye.y, eye.z]);
    const right = normalise(cross([0, 0, 1], back));
    const up = cross(back, right);
    // The cube's corners stay inside the square, however the view turns.
    const s = c / (1.45 * panel.limit);
    return (p) => [c + s * dot(p, right), TITLE + c - s * dot(p, up), dot(p, back)];
  }

  function polyline(points, colour, width, dash, marker) {
    const xy = points.map(([x, y]) => `${x.toFixed(1)},${y.toFixed(1)}`).join(" ");
    return `<polyline points="${xy}" fill="none" stroke="${colour}" stroke-width="${width}"` +
      ` stroke-linecap="round" stroke-linejoin="round"${dash ? ` stroke-dasharray="${dash}"` : ""}` +
      `${marker ? ` marker-end="url(#${marker})"` : ""}/>`;
  }
  function textAt([x, y], text, colour, size, anchor) {
    return `<text x="${x.toFixed(1)}" y="${y.toFixed(1)}" fill="${colour}" font-size="${size}"` +
      ` text-anchor="${anchor || "middle"}" dominant-baseline="middle">${svgText(text)}</text>`;
  }

  // The grid behind a panel: in 3-D the three walls of the cube [-1, 1]³ farthest from the
  // viewer; in 2-D the whole-number lines, the axes through 0 and their numbers.
  function backdrop(panel, project, eye, colours) {
    const out = [];
    const ticks = [-1, -0.5, 0, 0.5, 1];
    if (panel.dims === 3) {
      const back = [eye.x, eye.y, eye.z];
      for (let i = 0; i < 3; i++) {
        const wall = back[i] > 0 ? -1 : 1;
        const [j, k] = [(i + 1) % 3, (i + 2) % 3];
        const at = (u, v) => { const p = [0, 0, 0]; p[i] = wall; p[j] = u; p[k] = v; return project(p); };
        for (const t of ticks) {
          out.push(polyline([at(t, -1), at(t, 1)], colours.grid, 1));
          out.push(polyline([at(-1, t), at(1, t)], colours.grid, 1));
        }
      }
      return out;
    }
    const n = Math.floor(panel.limit);
    for (let t = -n; t <= n; t++) {
      const colour = t === 0 ? colours.muted : colours.grid;
      out.push(polyline([project([t, -panel.limit]), project([t, panel.limit])], colour, 1));
      out.push(polyline([project([-panel.limit, t]), project([panel.limit, t])], colour, 1));
      if (t) {
        out.push(textAt(project([t, -panel.limit]).map((v, k) => v - (k ? 9 : 0)), String(t), colours.text, 10));
        // The left numbers stop short of the bottom corner, which the bottom ones label.
        if (t > -n) out.push(textAt(project([-panel.limit, t]).map((v, k) => v + (k ? 0 : 4)), String(t), colours.text, 10, "start"));
      }
    }
    return out;
  }

  // Where a label may move to, in pixels, nearest first (upwards before downwards).
  const NUDGES = [];
  for (let dx = -18; dx <= 18; dx += 6) for (let dy = -15; dy <= 15; dy += 5) NUDGES.push([dx, dy]);
  NUDGES.sort((a, b) => Math.hypot(...a) - Math.hypot(...b) || a[1] - b[1] || a[0] - b[0]);

  // The labels as SVG text, each moved to the nearest offset where it prints over no label
  // placed before it: the main labels (moving frames, vectors) first, then the lines', then
  // the reference frame's (book/figures.py's separate_labels does the same for the figures).
  // A label's box is estimated from its length and size; it stays put if no offset is free.
  function placeLabels(specs) {
    const placed = [];
    const order = specs.map((_, i) => i).sort((a, b) => specs[a].rank - specs[b].rank || a - b);
    const at = specs.map((spec) => spec.at);
    for (const i of order) {
      const { text, size } = specs[i];
      const halfWidth = (0.3 * size * String(text).replace(/_/g, "").length) + 1;
      const halfHeight = size / 2 + 1;
      const box = ([dx, dy]) => [at[i][0] + dx - halfWidth, at[i][1] + dy - halfHeight,
        at[i][0] + dx + halfWidth, at[i][1] + dy + halfHeight];
      const free = NUDGES.find((nudge) => {
        const b = box(nudge);
        return !placed.some((p) => b[0] < p[2] && p[0] < b[2] && b[1] < p[3] && p[1] < b[3]);
      }) || [0, 0];
      placed.push(box(free));
      at[i] = [at[i][0] + free[0], at[i][1] + free[1]];
    }
    return specs.map((spec, i) => textAt(at[i], spec.text, spec.colour, spec.size));
  }

  // One panel as SVG markup: lines drawn far to near (each at its middle's depth), labels on top.
  function panelSvg(panel, id, colours, eye, size) {
    const project = projector(panel, eye, size);
    const thin = panel.dims === 3 ? 1 : 0.75;
    const lines = [];
    const labels = [];
    const markers = new Map();
    const arrow = (colour) => {
      if (!markers.has(colour)) markers.set(colour, `${id}-arrow-${markers.size}`);
      return markers.get(colour);
    };
    const add = (points, colour, width, dash, marker) => {
      const screen = points.map(project);
      const depth = (screen[0][2] + screen[screen.length - 1][2]) / 2;
      lines.push([depth, polyline(screen, colour, width, dash, marker)]);
      return screen;
    };
    const zero = panel.dims === 3 ? [0, 0, 0] : [0, 0];
    for (const [R, name, reference, length] of panel.frames) {
      for (let j = 0; j < panel.dims; j++) {
        const tip = scale(column(R, j), length);
        add([zero, tip], colours.axes[j], (reference ? 2 : 4) * thin, reference ? "6 5" : "");
        labels.push({ at: project(scale(tip, 1.14)), text: `${"xyz"[j]}_${label(name)}`, rank: reference ? 2 : 0,
          colour: reference ? colours.muted : colours.axisText[j], size: reference ? 13 : 16 });
      }
    }
    for (const [v, name, muted] of panel.vectors) {
      const colour = muted ? colours.muted : colours.point;
      const [, tip] = add([zero, v], colour, 3, "", arrow(colour));
      labels.push({ at: [tip[0] + 10, tip[1] - 10], text: label(name), rank: 0,
        colour: muted ? colours.muted : colours.pointText, size: 16 });
    }
    for (const line of panel.lines) {
      if (line.points.length < 2) continue;
      const axis = line.style === "axis" || line.style === "highlight";
      const colour = line.style === "highlight" ? colours.point : axis ? colours.axisLine : colours.guide;
      const screen = add(line.points, colour, axis ? 3 : line.style === "arc" ? 2.5 : 1.5,
        line.style === "guide" ? "2 4" : "");
      if (line.label) {
        const at = screen[line.style === "arc" ? Math.floor(screen.length / 2) : screen.length - 1];
        labels.push({ at, text: line.label, rank: 1, size: 13,
          colour: line.style === "highlight" ? colours.pointText : colours.text });
      }
    }
    lines.sort((a, b) => a[0] - b[0]);
    const defs = [...markers].map(([colour, marker]) => `<marker id="${marker}" viewBox="0 0 10 10" ` +
      `refX="7" refY="5" markerWidth="4" markerHeight="4" orient="auto-start-reverse">` +
      `<path d="M0,0L10,5L0,10z" fill="${colour}"/></marker>`).join("");
    return `<defs>${defs}</defs>` + backdrop(panel, project, eye, colours).join("") +
      lines.map(([, markup]) => markup).join("") + placeLabels(labels).join("") +
      textAt([size / 2, TITLE / 2], panel.title, colours.text, 14);
  }

  // --- the 3-D view: dragged with a mouse, or turned by the demo's own buttons ---------------

  const TURN = (15 * Math.PI) / 180;
  const DRAG = Math.PI / 360; // radians per pixel dragged
  const VIEW_BUTTONS = [
    ["left", "Turn left"], ["right", "Turn right"], ["up", "Turn up"], ["down", "Turn down"],
    ["reset", "Reset view"],
  ];

  // The camera's eye swung by ``azimuth`` about the vertical z axis and raised by
  // ``elevation`` (stopping short of the poles).
  function orbit(eye, azimuth, elevation) {
    const r = Math.hypot(eye.x, eye.y, eye.z);
    const limit = (80 * Math.PI) / 180;
    const a = Math.atan2(eye.y, eye.x) + azimuth;
    const e = Math.max(-limit, Math.min(limit, Math.asin(eye.z / r) + elevation));
    return { x: r * Math.cos(e) * Math.cos(a), y: r * Math.cos(e) * Math.sin(a), z: r * Math.sin(e) };
  }
  function turnedEye(eye, direction) {
    if (direction === "reset") return Object.assign({}, HOME);
    const turns = { left: [-TURN, 0], right: [TURN, 0], up: [0, TURN], down: [0, -TURN] };
    return orbit(eye, ...turns[direction]);
  }

  // --- one demo: controls, state, redraw ----------------------------------------------------

  function makeControl(spec, id, onChange) {
    const wrapper = document.createElement("div");
    wrapper.className = "rot-demo-control";
    const name = document.createElement("label");
    name.htmlFor = id;
    name.textContent = spec.label;
    wrapper.appendChild(name);
    let input;
    if (spec.kind === "slider") {
      // The range input walks the grid's positions, so that a grid may be finer in places.
      input = document.createElement("input");
      input.type = "range";
      Object.assign(input, { min: 0, max: spec.values.length - 1, step: 1 });
      input.value = String(spec.values.findIndex((v) => Math.abs(v - spec.value) < 1e-9));
      const shown = document.createElement("output");
      shown.htmlFor = id;
      const [symbol, spoken] = spec.unit;
      const show = () => {
        const value = g(spec.values[input.valueAsNumber]);
        shown.textContent = `${value}${symbol}`;
        input.setAttribute("aria-valuetext", spoken ? `${value} ${spoken}` : value);
      };
      show();
      input.addEventListener("input", () => { show(); onChange(); });
      wrapper.append(input, shown);
    } else {
      input = document.createElement("select");
      for (const [value, text] of spec.options) input.add(new Option(text, value, false, value === spec.value));
      input.addEventListener("change", onChange);
      wrapper.appendChild(input);
    }
    input.id = id;
    input.name = spec.name;
    return { wrapper: wrapper, input: input };
  }

  let demoCount = 0;
  // Screen readers hear one sentence per change, once the reader pauses.
  const ANNOUNCE_AFTER_MS = 600;

  function start(root) {
    const data = JSON.parse(root.querySelector("script.rot-demo-data").textContent);
    const scene = SCENES[data.demo];
    if (!scene) throw new Error(`no scene for demo ${data.demo}`);
    const controlsBox = root.querySelector(".rot-demo-controls");
    const plot = root.querySelector(".rot-demo-plot");
    const startValues = root.querySelector(".rot-demo-values");
    const values = document.createElement("div");
    values.className = "rot-demo-values rot-demo-values--live";
    startValues.after(values);
    const status = document.createElement("p");
    status.className = "rot-demo-status";
    status.setAttribute("role", "status");
    values.after(status);
    const specs = Object.fromEntries(data.controls.map((spec) => [spec.name, spec]));
    const inputs = {};
    demoCount += 1;
    data.controls.forEach((spec) => {
      const control = makeControl(spec, `rot-demo-${demoCount}-${spec.name}`, () => render(true));
      inputs[spec.name] = control.input;
      controlsBox.appendChild(control.wrapper);
    });
    const cameras = {};

    function readState() {
      const state = {};
      for (const spec of data.controls) {
        const input = inputs[spec.name];
        state[spec.name] = spec.kind === "slider" ? spec.values[input.valueAsNumber] : input.value;
        if (spec.kind === "choice") state[spec.name + "Text"] = input.selectedOptions[0].text;
      }
      return state;
    }

    let announceTimer = 0;
    function announce(sentence) {
      clearTimeout(announceTimer);
      announceTimer = setTimeout(() => {
        status.textContent = sentence;
        status.dataset.count = String(Number(status.dataset.count || 0) + 1); // for tests/site
      }, ANNOUNCE_AFTER_MS);
    }

    let renders = 0;
    let result = null;
    let colours = null;
    const svgs = [];
    const key = (p) => "scene" + (p ? String(p + 1) : "");
    const id = `rot-demo-${demoCount}`;

    // Draw every panel (or only panel ``only``, while its view is dragged).
    function draw(only) {
      result.panels.forEach((panel, p) => {
        if (only !== undefined && p !== only) return;
        const width = svgs[p].getBoundingClientRect().width || SIZE;
        const size = Math.round(Math.min(SIZE, Math.max(MIN_SIZE, width)));
        svgs[p].setAttribute("viewBox", `0 0 ${size} ${size + TITLE}`);
        svgs[p].innerHTML = panelSvg(panel, `${id}-${p}`, colours, cameras[key(p)] || HOME, size);
      });
    }
    function drawn() {
      renders += 1;
      root.dataset.renders = String(renders);
      // Read by the browser tests (tests/site) and benchmarks/bench_site.py.
      root.rotDemo = { state: result.state, rows: result.rows, renders: renders,
        drawn: Promise.resolve(), cameras: cameras };
    }

    function render(changed) {
      const state = readState();
      result = Object.assign(scene(data, state, specs), { state: state });
      colours = palette(root, data.colours);
      result.panels.forEach((panel, p) => {
        if (panel.dims === 3 && !cameras[key(p)]) cameras[key(p)] = Object.assign({}, HOME);
        if (!svgs[p]) svgs[p] = addPanel(panel, p);
      });
      draw();
      values.innerHTML = rowsHtml(result.rows);
      plot.setAttribute("aria-label", `${data.title}. ${result.summary}`);
      if (changed) announce(result.summary);
      drawn();
    }

    // A panel's SVG; a 3-D one turns when dragged with a mouse or pen (a finger scrolls the
    // page: CSS gives the plot ``touch-action: pan-y``, and on a touch screen the buttons turn).
    function addPanel(panel, p) {
      const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
      svg.setAttribute("class", "rot-demo-panel");
      svg.setAttribute("aria-hidden", "true");
      svg.dataset.dims = String(panel.dims);
      plot.appendChild(svg);
      if (panel.dims !== 3) return svg;
      svg.classList.add("rot-demo-panel--turns");
      svg.addEventListener("pointerdown", (down) => {
        if (down.pointerType === "touch" || down.button !== 0) return;
        down.preventDefault();
        svg.setPointerCapture(down.pointerId);
        let last = [down.clientX, down.clientY];
        let frame = 0;
        const move = (event) => {
          const [dx, dy] = [event.clientX - last[0], event.clientY - last[1]];
          last = [event.clientX, event.clientY];
          cameras[key(p)] = orbit(cameras[key(p)], -dx * DRAG, dy * DRAG);
          frame = frame || requestAnimationFrame(() => { frame = 0; draw(p); });
        };
        const up = () => {
          svg.removeEventListener("pointermove", move);
          svg.removeEventListener("pointerup", up);
          svg.removeEventListener("pointercancel", up);
          cancelAnimationFrame(frame);
          draw(p);
          drawn();
        };
        svg.addEventListener("pointermove", move);
        svg.addEventListener("pointerup", up);
        svg.addEventListener("pointercancel", up);
      });
      return svg;
    }

    controlsBox.hidden = false;
    plot.hidden = false;
    root.classList.add("rot-demo--live");
    root.classList.toggle("rot-demo--touch", window.matchMedia("(pointer: coarse)").matches);
    render(false);
    if (Object.keys(cameras).length) {
      const buttons = document.createElement("div");
      buttons.className = "rot-demo-view";
      buttons.setAttribute("role", "group");
      buttons.setAttribute("aria-label", "Turn the 3-D view");
      for (const [direction, text] of VIEW_BUTTONS) {
        const button = document.createElement("button");
        button.type = "button";
        button.textContent = text;
        button.dataset.turn = direction;
        button.addEventListener("click", () => {
          for (const name of Object.keys(cameras)) cameras[name] = turnedEye(cameras[name], direction);
          draw();
          drawn();
          announce(direction === "reset" ? "View reset to the start." : `View turned ${direction}.`);
        });
        buttons.appendChild(button);
      }
      plot.after(buttons);
    }
    // Re-colour the drawing when the reader switches between light and dark, and draw it
    // again at its new size when the plot's width changes (a phone turned sideways).
    new MutationObserver(() => render(false)).observe(document.documentElement,
      { attributes: true, attributeFilter: ["data-theme"] });
    let drawnWidth = plot.clientWidth;
    new ResizeObserver(() => {
      if (Math.abs(plot.clientWidth - drawnWidth) < 8) return;
      drawnWidth = plot.clientWidth;
      draw();
    }).observe(plot);
  }

  // Every demo starts as soon as the document is parsed (a few tens of milliseconds each at
  // 4x CPU): on a page with formulas the article is still hidden until MathJax has typeset
  // it (book/_ext/site_pages.py), and a demo further down grows out of sight, so that its
  // growing from the static image to the live demo shifts nothing under the reader (CLS).
  // Started later, when scrolled into view, or even at the first idle moment after load,
  // it could grow under the reader's eyes (CLS up to 0.56 in benchmarks/bench_site.py).
  function startAll() {
    document.querySelectorAll("figure.rot-demo").forEach(start);
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", startAll);
  else startAll();
})();

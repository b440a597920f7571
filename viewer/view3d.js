  // ---- a spatial run's picture (geometry.json dims 3): WebGL, an orbiting orthographic camera ------
  // viewer/view3d.js, put into view.html by viewer/embed.cmake.  No library: the scene is polylines,
  // a grid and axes.  A point P (m, the run's frame) goes to canvas pixels by
  //   px = cx + s right.(P - target),  py = cy - s up.(P - target),  depth = back.(P - target)
  // with the camera's axes from its azimuth a about world x (the local vertical, up as on the planar
  // page) and its elevation e:  b_h = cos a z - sin a y,  right = -cos a y - sin a z,
  //   back = cos e b_h + sin e x,  up = cos e x - sin e b_h   (right x up = back).
  // a = e = 0 is the planar page's picture: x up, y to the left, z towards the viewer.
  function flexsimView3d(glCanvas, box) {
    const gl = glCanvas.getContext("webgl", { antialias: false, preserveDrawingBuffer: true });
    if (!gl) throw new Error("flexsim view: this browser gives no WebGL context, which a spatial run's picture needs");
    const VS = `attribute vec3 p; attribute vec3 q; attribute float side; attribute float width; attribute vec3 color;
      uniform mat4 m; uniform vec2 clipPerPx; varying vec3 c;
      void main() {   // a segment p-q widened to 'width' px on the screen, or a point of that size
        vec4 a = m * vec4(p, 1.0), b = m * vec4(q, 1.0);
        vec2 d = (b.xy - a.xy) / clipPerPx;
        float L = length(d);
        vec2 n = L > 0.0 ? vec2(-d.y, d.x) / L : vec2(0.0);
        gl_Position = vec4(a.xy + n * side * 0.5 * width * clipPerPx, a.z, 1.0);
        gl_PointSize = width; c = color;
      }`;
    const FS = `precision mediump float; varying vec3 c; uniform bool round;
      void main() { if (round && length(gl_PointCoord - 0.5) > 0.5) discard; gl_FragColor = vec4(c, 1.0); }`;
    const shader = (type, text) => {
      const s = gl.createShader(type); gl.shaderSource(s, text); gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
      return s;
    };
    const prog = gl.createProgram();
    gl.attachShader(prog, shader(gl.VERTEX_SHADER, VS)); gl.attachShader(prog, shader(gl.FRAGMENT_SHADER, FS));
    gl.linkProgram(prog); gl.useProgram(prog);
    const buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    const N = 11;   // floats a vertex: p, q, side, width, color
    [["p", 3, 0], ["q", 3, 3], ["side", 1, 6], ["width", 1, 7], ["color", 3, 8]].forEach(([name, size, at]) => {
      const loc = gl.getAttribLocation(prog, name);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, size, gl.FLOAT, false, 4 * N, 4 * at);
    });
    const uM = gl.getUniformLocation(prog, "m"), uPx = gl.getUniformLocation(prog, "clipPerPx");
    const uRound = gl.getUniformLocation(prog, "round");
    gl.enable(gl.DEPTH_TEST); gl.depthFunc(gl.LEQUAL);

    const cam = { a: 0, e: 0, s: 1, cx: 0, cy: 0, target: [0, 0, 0] };
    const radius = Math.max(0.5, 0.5 * Math.hypot(box.max[0] - box.min[0], box.max[1] - box.min[1], box.max[2] - box.min[2]));
    function axes() {
      const ca = Math.cos(cam.a), sa = Math.sin(cam.a), ce = Math.cos(cam.e), se = Math.sin(cam.e);
      const bh = [0, -sa, ca], right = [0, -ca, -sa];
      return { right, back: bh.map((v, i) => ce * v + se * [1, 0, 0][i]), up: bh.map((v, i) => ce * [1, 0, 0][i] - se * v) };
    }
    const dot = (u, v) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    function project(x, y, z) {   // canvas pixels and depth (m, towards the viewer)
      const { right, up, back } = axes(), d = [x - cam.target[0], y - cam.target[1], z - cam.target[2]];
      return [cam.cx + cam.s * dot(right, d), cam.cy - cam.s * dot(up, d), dot(back, d)];
    }
    function reset(w, h) {   // the default view: turned 35 deg about the local vertical, 25 deg from above
      cam.a = 35 * Math.PI / 180; cam.e = 25 * Math.PI / 180;
      cam.target = [0, 1, 2].map((i) => (box.min[i] + box.max[i]) / 2);
      cam.s = 0.9 * Math.min(w, h) / (2 * radius); cam.cx = w / 2; cam.cy = h / 2;
    }
    // the projection as a clip-space matrix (column-major): X = 2 px / w - 1, Y = 1 - 2 py / h, Z = -depth / (2 R)
    function matrix(w, h) {
      const { right, up, back } = axes(), t = cam.target, R = 2 * radius + Math.hypot(...t);
      const rows = [right.map((v) => 2 * cam.s * v / w), up.map((v) => 2 * cam.s * v / h), back.map((v) => -v / R)];
      const off = [2 * cam.cx / w - 1, 1 - 2 * cam.cy / h, 0];
      const M = new Float32Array(16);
      for (let r = 0; r < 3; ++r) {
        for (let c = 0; c < 3; ++c) M[4 * c + r] = rows[r][c];
        M[12 + r] = off[r] - dot(rows[r], t);
      }
      M[15] = 1;
      return M;
    }
    // a frame's vertices, in arrays kept and grown: a segment a-b is 6 (a+ a- b+, a- b- b+: b's own sides
    // are reversed), a dot one
    function Batch() { this.data = new Float32Array(N * 1536); this.n = 0; }
    Batch.prototype.vertex = function (p, q, side, width, c) {
      if (this.n + N > this.data.length) { const d = new Float32Array(2 * this.data.length); d.set(this.data); this.data = d; }
      const d = this.data, k = this.n;
      d[k] = p[0]; d[k + 1] = p[1]; d[k + 2] = p[2]; d[k + 3] = q[0]; d[k + 4] = q[1]; d[k + 5] = q[2];
      d[k + 6] = side; d[k + 7] = width; d[k + 8] = c[0]; d[k + 9] = c[1]; d[k + 10] = c[2];
      this.n = k + N;
    };
    Batch.prototype.segment = function (a, b, width, c) {
      this.vertex(a, b, 1, width, c); this.vertex(a, b, -1, width, c); this.vertex(b, a, -1, width, c);
      this.vertex(a, b, -1, width, c); this.vertex(b, a, 1, width, c); this.vertex(b, a, -1, width, c);
    };
    Batch.prototype.dot = function (p, width, c) { this.vertex(p, p, 0, width, c); };
    // what a frame draws: segments (wide lines), dots (round points) and dots over everything (the end effector)
    const segments = new Batch(), dots = new Batch(), topDots = new Batch();
    function render(w, h) {
      gl.viewport(0, 0, w, h);
      gl.clearColor(1, 1, 1, 1); gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.uniformMatrix4fv(uM, false, matrix(w, h)); gl.uniform2f(uPx, 2 / w, 2 / h);
      const draw = (batch, mode, round) => {
        gl.uniform1i(uRound, round ? 1 : 0);
        gl.bufferData(gl.ARRAY_BUFFER, batch.data.subarray(0, batch.n), gl.STREAM_DRAW);
        gl.drawArrays(mode, 0, batch.n / N);
        batch.n = 0;
      };
      draw(segments, gl.TRIANGLES, false);
      draw(dots, gl.POINTS, true);
      gl.disable(gl.DEPTH_TEST);
      draw(topDots, gl.POINTS, true);
      gl.enable(gl.DEPTH_TEST);
    }
    function pixel(x, y) {   // the picture's RGBA at canvas pixel (x, y), the labels above it aside
      const d = new Uint8Array(4);
      gl.readPixels(Math.round(x), glCanvas.height - 1 - Math.round(y), 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, d);
      return Array.from(d);
    }
    return { cam, project, reset, render, pixel, segments, dots, topDots, radius, extent: box };
  }

// The run viewer (experiments/viewer/run_view.html): time line, pose, and a frame scrubber
// showing the camera image with its features, the frame's numbers and the ring at the
// latest decision. Every plot is drawn by plotly.js. ?frame=K opens frame K.
'use strict';

(function () {
  var D = NBV.data();
  var F = D.frames;
  var N = F.frame.length;
  var models = D.models;
  var POSE = ['x', 'y', 'z', 'alpha', 'beta', 'gamma'];
  var summary = D.summary;
  var trueModel = summary && summary.true_model ? summary.true_model : null;
  var poseModel = trueModel || (summary && summary.identified_model) || models[0];

  function column(table, name) { return table && table[name] ? table[name] : null; }
  function color(m) { return NBV.colors[models.indexOf(m) % NBV.colors.length]; }

  // ---- decisions: one entry per decision with its candidates ----
  var decisions = [];
  if (D.decisions) {
    var dc = D.decisions;
    for (var r = 0; r < dc.decision.length; ++r) {
      var id = dc.decision[r];
      var d = decisions.length ? decisions[decisions.length - 1] : null;
      if (!d || d.decision !== id) {
        d = {decision: id, frame: dc.frame[r], t: dc.t[r], planner: dc.planner ? dc.planner[r] : '',
             entropy: dc.entropy_bits ? dc.entropy_bits[r] : null, candidates: []};
        decisions.push(d);
      }
      d.candidates.push({x: dc.camera_x[r], y: dc.camera_y[r],
                         angle: dc.target_angle ? dc.target_angle[r] : null,
                         gain: dc.gain_bits ? dc.gain_bits[r] : null, chosen: dc.chosen[r] === 1});
    }
  }
  function latestDecision(frame) {
    var best = null;
    decisions.forEach(function (d) { if (d.frame <= frame) best = d; });
    return best;
  }

  // ---- features: row indices of features.csv per frame ----
  var featuresByFrame = {};
  if (D.features) {
    D.features.frame.forEach(function (f, i) {
      (featuresByFrame[f] = featuresByFrame[f] || []).push(i);
    });
  }
  var detailsRow = {};
  if (D.details) D.details.frame.forEach(function (f, i) { detailsRow[f] = i; });

  // ---- header ----
  document.getElementById('versions').textContent =
      'plotly.js ' + D.plotly_version + ' (Debian python3-plotly, embedded) \u00b7 nbv ' +
      (D.version || 'unknown').trim() + ' \u00b7 ' + D.run_dir + ' \u00b7 ' + N + ' frames, ' +
      decisions.length + ' decisions' + (D.features ? '' : ' \u00b7 no frames kept (nbv run --keep-frames)');
  document.getElementById('config').textContent = D.config_yaml || '(no config.yaml)';
  NBV.keyValueTable(document.getElementById('summary-table'), summary);

  // ---- time line: probabilities, entropy, decisions, cursor ----
  var timelineTraces = models.map(function (m) {
    return {x: F.t, y: F['p_' + m], name: 'P(' + m + ')' + (m === trueModel ? ' (true)' : ''),
            mode: 'lines', line: {color: color(m), width: m === trueModel ? 2.5 : 1.5}};
  });
  timelineTraces.push({x: F.t, y: F.entropy_bits, name: 'entropy H (bits)', yaxis: 'y2',
                       mode: 'lines', line: {color: '#444', dash: 'dash', width: 1}});
  timelineTraces.push({x: decisions.map(function (d) { return d.t; }),
                       y: decisions.map(function () { return 1.04; }), name: 'decisions',
                       mode: 'markers', marker: {symbol: 'triangle-down', size: 8, color: '#555'},
                       text: decisions.map(function (d) { return 'decision ' + d.decision + ' (' + d.planner + ')'; }),
                       hoverinfo: 'text+x'});
  var decisionShapes = decisions.map(function (d) {
    return {type: 'line', x0: d.t, x1: d.t, yref: 'paper', y0: 0, y1: 1,
            line: {color: '#999', width: 1, dash: 'dot'}};
  });
  function cursorShape(t, xref) {
    return {type: 'line', x0: t, x1: t, xref: xref || 'x', yref: 'paper', y0: 0, y1: 1,
            line: {color: '#d00', width: 1.5}};
  }
  var timelineLayout = {
    margin: {l: 50, r: 60, t: 10, b: 40}, xaxis: {title: 't (s)'},
    yaxis: {title: 'P(M_i)', range: [-0.02, 1.08]},
    yaxis2: {title: 'H (bits)', overlaying: 'y', side: 'right', rangemode: 'tozero', showgrid: false},
    legend: {orientation: 'h', y: -0.2}, shapes: decisionShapes.concat([cursorShape(F.t[0])])
  };

  // ---- pose: the pose model's six parameters, estimate +- 2 sd, reference, truth ----
  document.getElementById('pose-title').textContent =
      'Pose of ' + poseModel + (poseModel === trueModel ? ' (the true model)' : '') +
      ': estimate \u00b1 2\u03c3 (filter), reference (odometry), ground truth';
  var poseTraces = [];
  var poseLayout = {grid: {rows: 2, columns: 3, pattern: 'independent'},
                    margin: {l: 50, r: 10, t: 30, b: 40}, showlegend: true,
                    legend: {orientation: 'h', y: -0.12}, annotations: [], shapes: []};
  POSE.forEach(function (p, i) {
    var axis = i === 0 ? '' : String(i + 1);
    var angle = i >= 3;
    var scale = angle ? 180 / Math.PI : 1;
    function scaled(values) {
      return values ? values.map(function (v) { return v === null ? null : v * scale; }) : null;
    }
    if (!F[poseModel + '_' + p] || !F[poseModel + '_sd_' + p]) return;  // not in frames.csv
    var mean = scaled(F[poseModel + '_' + p]);
    var sd = scaled(F[poseModel + '_sd_' + p]);
    var upper = mean.map(function (v, k) { return v === null || sd[k] === null ? null : v + 2 * sd[k]; });
    var lower = mean.map(function (v, k) { return v === null || sd[k] === null ? null : v - 2 * sd[k]; });
    var show = i === 0;
    var xa = 'x' + axis, ya = 'y' + axis;
    poseTraces.push({x: F.t, y: upper, xaxis: xa, yaxis: ya, mode: 'lines', line: {width: 0},
                     hoverinfo: 'skip', showlegend: false, legendgroup: 'band'});
    poseTraces.push({x: F.t, y: lower, xaxis: xa, yaxis: ya, mode: 'lines', line: {width: 0},
                     fill: 'tonexty', fillcolor: 'rgba(31,119,180,0.25)', name: '\u00b1 2\u03c3',
                     showlegend: show, legendgroup: 'band'});
    poseTraces.push({x: F.t, y: mean, xaxis: xa, yaxis: ya, mode: 'lines', name: 'estimate',
                     line: {color: '#1f77b4', width: 1.5}, showlegend: show, legendgroup: 'est'});
    if (F['ref_' + p]) {
      poseTraces.push({x: F.t, y: scaled(F['ref_' + p]), xaxis: xa, yaxis: ya, mode: 'lines',
                       name: 'reference (odometry)', line: {color: '#2ca02c', width: 1.2},
                       showlegend: show, legendgroup: 'ref'});
    }
    if (F['true_' + p]) {
      poseTraces.push({x: F.t, y: scaled(F['true_' + p]), xaxis: xa, yaxis: ya, mode: 'lines',
                       name: 'ground truth', line: {color: '#d62728', width: 1, dash: 'dot'},
                       showlegend: show, legendgroup: 'true'});
    }
    poseLayout['xaxis' + axis] = {title: i >= 3 ? 't (s)' : ''};
    poseLayout['yaxis' + axis] = {title: p + (angle ? ' (deg)' : ' (m)')};
  });

  // ---- camera image with its features ----
  var W = D.image_size[0] || 320, H = D.image_size[1] || 240;
  function featureTraces(frame) {
    var rows = featuresByFrame[frame] || [];
    var groups = {};
    var order = [];
    rows.forEach(function (i) {
      var matched = models.filter(function (m) { return D.features[m + '_feature'][i] >= 0; });
      var inl = matched.map(function (m) { return D.features[m + '_inlier'][i]; });
      var key = matched.length ? matched.join('+') : 'unmatched';
      var status = !matched.length ? '' : inl.every(function (v) { return v === 1; }) ? 'inlier'
                 : inl.every(function (v) { return v === 0; }) ? 'outlier'
                 : inl.every(function (v) { return v === -1; }) ? 'no estimate' : 'mixed';
      var g = key + (status ? ' \u00b7 ' + status : '');
      if (!groups[g]) { groups[g] = {key: key, matched: matched, status: status, x: [], y: [], text: []}; order.push(g); }
      groups[g].x.push(D.features.u[i]);
      groups[g].y.push(D.features.v[i]);
      groups[g].text.push('feature ' + D.features.feature[i] + ', disparity ' +
          NBV.format(D.features.disparity_px[i]) + ' px' + matched.map(function (m) {
            var v = D.features[m + '_inlier'][i];
            return '<br>' + m + ' feature ' + D.features[m + '_feature'][i] +
                   (v === 1 ? ' (inlier)' : v === 0 ? ' (outlier)' : ' (no estimate)');
          }).join(''));
    });
    var symbols = {'inlier': 'circle', 'outlier': 'x', 'mixed': 'triangle-up', 'no estimate': 'square'};
    return order.map(function (g) {
      var G = groups[g];
      var c = G.matched.length === 0 ? '#bbbbbb' : G.matched.length === 1 ? color(G.matched[0]) : '#ffffff';
      return {x: G.x, y: G.y, text: G.text, hoverinfo: 'text', mode: 'markers', type: 'scatter',
              name: g + ' (' + G.x.length + ')',
              marker: G.matched.length === 0
                  ? {symbol: 'circle', size: 4, color: c}
                  : {symbol: symbols[G.status], size: 8, color: c,
                     line: {color: G.matched.length > 1 ? '#000' : c, width: 1}}};
    });
  }
  function cameraLayout(k) {
    var image = D.images[k];
    return {
      margin: {l: 30, r: 10, t: 30, b: 30},
      title: {text: 'left camera, frame ' + F.frame[k] + (image ? '' : ' (no image kept)'),
              font: {size: 13}, x: 0.02, xanchor: 'left'},
      xaxis: {range: [0, W], showgrid: false, zeroline: false, constrain: 'domain'},
      yaxis: {range: [H, 0], showgrid: false, zeroline: false, scaleanchor: 'x'},
      legend: {orientation: 'h', y: -0.08, font: {size: 10}},
      images: image ? [{source: image, xref: 'x', yref: 'y', x: 0, y: 0, sizex: W, sizey: H,
                        xanchor: 'left', yanchor: 'top', sizing: 'stretch', layer: 'below'}] : []
    };
  }

  // ---- the ring seen from above: robot, object, the latest decision's gains ----
  var radius = D.ring_radius_m;
  function headingLine(x, y, heading, length, style, name) {
    return {x: [x, x + length * Math.cos(heading)], y: [y, y + length * Math.sin(heading)],
            mode: 'lines', line: style, name: name, hoverinfo: 'skip', showlegend: false};
  }
  function ringTraces(k) {
    var traces = [];
    var frame = F.frame[k];
    var d = latestDecision(frame);
    var ringR = radius;
    if (!ringR && d && d.candidates.length) ringR = Math.hypot(d.candidates[0].x, d.candidates[0].y);
    if (ringR) {
      var cx = [], cy = [];
      for (var a = 0; a <= 360; a += 3) { cx.push(ringR * Math.cos(a * Math.PI / 180)); cy.push(ringR * Math.sin(a * Math.PI / 180)); }
      traces.push({x: cx, y: cy, mode: 'lines', line: {color: '#ccc'}, name: 'ring', hoverinfo: 'skip'});
    }
    if (d) {
      var hasGain = d.candidates.some(function (c) { return c.gain !== null; });
      traces.push({x: d.candidates.map(function (c) { return c.x; }),
                   y: d.candidates.map(function (c) { return c.y; }), mode: 'markers',
                   name: 'candidates of decision ' + d.decision,
                   text: d.candidates.map(function (c) { return 'I = ' + NBV.format(c.gain) + ' bits'; }),
                   hoverinfo: 'text',
                   marker: hasGain ? {size: 10, color: d.candidates.map(function (c) { return c.gain; }),
                                      colorscale: 'Viridis', showscale: true,
                                      colorbar: {title: 'I (bits)', len: 0.8, thickness: 12}}
                                   : {size: 8, color: '#999'}});
      var chosen = d.candidates.filter(function (c) { return c.chosen; });
      traces.push({x: chosen.map(function (c) { return c.x; }), y: chosen.map(function (c) { return c.y; }),
                   mode: 'markers', name: 'chosen u*', hoverinfo: 'name',
                   marker: {symbol: 'star', size: 16, color: '#d62728', line: {color: '#000', width: 1}}});
    }
    if (D.details && detailsRow[frame] !== undefined) {
      var i = detailsRow[frame], T = D.details;
      if (T.true_camera_x && T.true_camera_x[i] !== null) {
        traces.push({x: [T.true_camera_x[i]], y: [T.true_camera_y[i]], mode: 'markers', name: 'camera (true)',
                     marker: {size: 9, color: 'rgba(0,0,0,0.25)'}, hoverinfo: 'name'});
        traces.push(headingLine(T.true_camera_x[i], T.true_camera_y[i], T.true_camera_heading[i], 0.3,
                                {color: 'rgba(0,0,0,0.25)', width: 2}));
      }
      traces.push({x: [T.camera_x[i]], y: [T.camera_y[i]], mode: 'markers', name: 'camera (odometry)',
                   marker: {size: 10, color: '#000', symbol: 'diamond'}, hoverinfo: 'name'});
      traces.push(headingLine(T.camera_x[i], T.camera_y[i], T.camera_heading[i], 0.3, {color: '#000', width: 2}));
    }
    if (F.true_x && F.true_x[k] !== null) {
      traces.push({x: [F.true_x[k]], y: [F.true_y[k]], mode: 'markers', name: 'object (true)',
                   marker: {size: 14, symbol: 'square', color: 'rgba(214,39,40,0.4)'}, hoverinfo: 'name'});
      traces.push(headingLine(F.true_x[k], F.true_y[k], F.true_gamma[k], 0.25, {color: '#d62728', width: 2}));
    }
    var leader = models.reduce(function (a, m) { return F['p_' + m][k] > F['p_' + a][k] ? m : a; }, models[0]);
    if (F[leader + '_x'] && F[leader + '_x'][k] !== null) {
      traces.push({x: [F[leader + '_x'][k]], y: [F[leader + '_y'][k]], mode: 'markers',
                   name: 'estimate of ' + leader + ' (most likely)',
                   marker: {size: 10, symbol: 'square-open', color: color(leader), line: {width: 2}}, hoverinfo: 'name'});
      traces.push(headingLine(F[leader + '_x'][k], F[leader + '_y'][k], F[leader + '_gamma'][k], 0.25,
                              {color: color(leader), width: 2, dash: 'dot'}));
    }
    return traces;
  }
  function ringLayout(k) {
    var d = latestDecision(F.frame[k]);
    var R = (radius || 1) * 1.25;
    return {margin: {l: 40, r: 10, t: 30, b: 30},
            title: {text: d ? 'ring from above, decision ' + d.decision + ' at ' + NBV.format(d.t) + ' s'
                            : 'ring from above (no decision yet)', font: {size: 13},
                   x: 0.02, xanchor: 'left'},
            xaxis: {range: [-R, R], title: 'x (m)', zeroline: false},
            yaxis: {range: [-R, R], scaleanchor: 'x', title: 'y (m)', zeroline: false},
            legend: {orientation: 'h', y: -0.15, font: {size: 10}}};
  }

  // ---- the frame's numbers ----
  function frameTable(k) {
    var table = document.getElementById('frame-table');
    table.innerHTML = '';
    var frame = F.frame[k];
    var i = D.details ? detailsRow[frame] : undefined;
    var head = NBV.element('tr');
    ['model', 'P(M_i)', 'matches', 'inliers', 'log-likelihood'].forEach(function (h, c) {
      head.appendChild(NBV.element('th', c === 0 ? {'class': 'key'} : {}, h));
    });
    table.appendChild(head);
    var leader = models.reduce(function (a, m) { return F['p_' + m][k] > F['p_' + a][k] ? m : a; }, models[0]);
    models.forEach(function (m) {
      var row = NBV.element('tr', {'data-model': m, 'class': m === leader ? 'leader' : ''});
      var name = NBV.element('td', {'class': 'key'});
      name.appendChild(NBV.element('span', {'class': 'swatch', style: 'background:' + color(m)}));
      name.appendChild(document.createTextNode(m + (m === trueModel ? ' (true)' : '')));
      row.appendChild(name);
      function cell(field, value) {
        row.appendChild(NBV.element('td', {'data-model': m, 'data-field': field,
                                           'data-value': value === null || value === undefined ? '' : String(value)},
                                    value === null || value === undefined ? '\u2014' : NBV.format(value)));
      }
      cell('p', F['p_' + m][k]);
      cell('matches', F['matches_' + m][k]);
      cell('inliers', i !== undefined ? D.details['inliers_' + m][i] : null);
      cell('log_likelihood', i !== undefined ? D.details['loglik_' + m][i] : null);
      table.appendChild(row);
    });
    var d = latestDecision(frame);
    document.getElementById('frame-label').textContent =
        'frame ' + frame + ' / ' + F.frame[N - 1] + ', t = ' + NBV.format(F.t[k]) + ' s, ' +
        F.features[k] + ' features, H = ' + NBV.format(F.entropy_bits[k]) + ' bits' +
        (F.robot_idle && F.robot_idle[k] === 1 ? ', robot idle' : ', robot moving') +
        (d ? ', latest decision ' + d.decision : '');
  }

  // ---- drawing a frame ----
  var slider = document.getElementById('slider');
  slider.max = String(N - 1);
  var current = -1;
  var drawing = null;
  var wanted = null;
  function show(k) {
    k = Math.max(0, Math.min(N - 1, k));
    if (drawing) { wanted = k; return drawing; }
    current = k;
    slider.value = String(k);
    slider.setAttribute('value', String(k));
    document.body.setAttribute('data-frame', String(F.frame[k]));
    document.getElementById('camera').setAttribute('data-image-frame', D.images[k] ? String(F.frame[k]) : '');
    frameTable(k);
    var t = F.t[k];
    var poseShapes = POSE.map(function (p, i) { return cursorShape(t, 'x' + (i === 0 ? '' : i + 1)); });
    drawing = Promise.all([
      Plotly.relayout('timeline', {shapes: decisionShapes.concat([cursorShape(t)])}),
      Plotly.relayout('pose', {shapes: poseShapes}),
      Plotly.react('camera', featureTraces(F.frame[k]), cameraLayout(k), NBV.plotConfig),
      Plotly.react('ring', ringTraces(k), ringLayout(k), NBV.plotConfig)
    ]).then(function () {
      drawing = null;
      if (wanted !== null) { var w = wanted; wanted = null; return show(w); }
    });
    return drawing;
  }

  function initialFrame() {
    var q = new URLSearchParams(window.location.search).get('frame');
    if (q === null) return N - 1;
    var frame = Number(q);
    var k = F.frame.indexOf(frame);
    if (!Number.isInteger(frame) || k < 0) {
      window.nbvReportError('?frame=' + q + ' is not a frame of this run (0 to ' + F.frame[N - 1] + ')');
      return N - 1;
    }
    return k;
  }

  var timer = null;
  function play() {
    var button = document.getElementById('play');
    if (timer) { clearInterval(timer); timer = null; button.textContent = 'play'; return; }
    if (current >= N - 1) show(0);
    button.textContent = 'pause';
    timer = setInterval(function () {
      if (current >= N - 1) { play(); return; }
      if (!drawing) show(current + 1);
    }, 200);
  }
  slider.addEventListener('input', function () { show(Number(slider.value)); });
  document.getElementById('prev').addEventListener('click', function () { show(current - 1); });
  document.getElementById('next').addEventListener('click', function () { show(current + 1); });
  document.getElementById('play').addEventListener('click', play);
  document.addEventListener('keydown', function (e) {
    if (e.key === 'ArrowLeft') { show(current - 1); e.preventDefault(); }
    else if (e.key === 'ArrowRight') { show(current + 1); e.preventDefault(); }
    else if (e.key === 'Home') { show(0); e.preventDefault(); }
    else if (e.key === 'End') { show(N - 1); e.preventDefault(); }
    else if (e.key === ' ') { play(); e.preventDefault(); }
  });

  Promise.all([
    Plotly.newPlot('timeline', timelineTraces, timelineLayout, NBV.plotConfig),
    Plotly.newPlot('pose', poseTraces, poseLayout, NBV.plotConfig),
    Plotly.newPlot('camera', [], cameraLayout(0), NBV.plotConfig),
    Plotly.newPlot('ring', [], ringLayout(0), NBV.plotConfig)
  ]).then(function () {
    document.getElementById('timeline').on('plotly_click', function (e) {
      if (!e.points.length) return;
      var t = e.points[0].x, best = 0;
      F.t.forEach(function (v, i) { if (Math.abs(v - t) < Math.abs(F.t[best] - t)) best = i; });
      show(best);
    });
    return show(initialFrame());
  }).then(function () {
    document.body.setAttribute('data-state', 'ready');
  }).catch(function (e) {
    window.nbvReportError('drawing failed: ' + (e && e.stack || e));
    document.body.setAttribute('data-state', 'failed');
  });
})();

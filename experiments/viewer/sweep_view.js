// The sweep index (experiments/viewer/sweep_view.html): summary.csv as a table with a link
// to each trial's run viewer, decisions to identify per planner, and Fig. 4.
'use strict';

(function () {
  var D = NBV.data();
  var S = D.summary;
  document.getElementById('versions').textContent =
      'plotly.js ' + D.plotly_version + ' (Debian python3-plotly) \u00b7 ' + D.sweep_dir +
      ' \u00b7 ' + D.trials.length + ' trial pages';

  var pages = {};
  D.trials.forEach(function (t) { pages[t.trial] = t.page; });
  var table = document.getElementById('trials-table');
  if (!S || !S.trial) {
    table.appendChild(NBV.element('tr', {}, 'no summary.csv'));
  } else {
    var columns = Object.keys(S);
    var head = NBV.element('tr');
    columns.forEach(function (c) { head.appendChild(NBV.element('th', {'class': 'key'}, c)); });
    table.appendChild(head);
    S.trial.forEach(function (trial, r) {
      var row = NBV.element('tr', {'data-trial': trial});
      columns.forEach(function (c) {
        var td = NBV.element('td', c === 'trial' ? {'class': 'key'} : {});
        if (c === 'trial' && pages[trial]) {
          td.appendChild(NBV.element('a', {href: pages[trial]}, trial));
        } else {
          td.textContent = NBV.format(S[c][r]);
        }
        row.appendChild(td);
      });
      table.appendChild(row);
    });
  }

  var fig4 = document.getElementById('fig4');
  if (!D.fig4.length) fig4.textContent = 'no fig4_*.png (nbv sweep --no-figures)';
  D.fig4.forEach(function (f) {
    var img = NBV.element('img', {src: f.src, alt: f.name, title: f.name});
    img.style.maxWidth = '100%';
    fig4.appendChild(img);
  });

  var traces = [];
  if (S && S.planner) {
    var planners = [];
    S.planner.forEach(function (p) { if (planners.indexOf(p) < 0) planners.push(p); });
    traces = planners.map(function (p, i) {
      var y = [], text = [];
      S.planner.forEach(function (q, r) {
        if (q === p && S.decisions_to_identify[r] !== null) { y.push(S.decisions_to_identify[r]); text.push(S.trial[r]); }
      });
      var total = S.planner.filter(function (q) { return q === p; }).length;
      return {type: 'box', y: y, text: text, name: p + ' (' + y.length + '/' + total + ' identified)',
              boxpoints: 'all', jitter: 0.4, pointpos: 0, marker: {color: NBV.colors[i % NBV.colors.length]}};
    });
  }
  Plotly.newPlot('decisions-plot', traces,
                 {margin: {l: 50, r: 10, t: 10, b: 40}, yaxis: {title: 'decisions', rangemode: 'tozero'},
                  showlegend: false}, NBV.plotConfig)
      .then(function () { document.body.setAttribute('data-state', 'ready'); })
      .catch(function (e) {
        window.nbvReportError('drawing failed: ' + (e && e.stack || e));
        document.body.setAttribute('data-state', 'failed');
      });
})();

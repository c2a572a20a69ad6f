// Shared by the run page and the sweep page (experiments/viewer/): reading the embedded
// data, formatting values, tables of key/value pairs.
'use strict';

var NBV = window.NBV = {};

// The data `nbv view` embedded (<script type="application/json" id="nbv-data">).
NBV.data = function () {
  return JSON.parse(document.getElementById('nbv-data').textContent);
};

// Plotly's default colours, one per model in model order.
NBV.colors = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2',
              '#7f7f7f', '#bcbd22', '#17becf'];

// A value for a table cell: numbers with 6 significant digits, null as "null".
NBV.format = function (v) {
  if (v === null || v === undefined) return 'null';
  if (typeof v === 'number') {
    if (Number.isInteger(v)) return String(v);
    return String(Number(v.toPrecision(6)));
  }
  if (typeof v === 'object') return JSON.stringify(v);
  return String(v);
};

NBV.element = function (tag, attributes, text) {
  var el = document.createElement(tag);
  Object.keys(attributes || {}).forEach(function (k) { el.setAttribute(k, attributes[k]); });
  if (text !== undefined) el.textContent = text;
  return el;
};

// Every key of `object` (summary.json) as one row, in the file's order: new keys show up
// without a change here.
NBV.keyValueTable = function (table, object) {
  table.innerHTML = '';
  if (!object) {
    table.appendChild(NBV.element('tr', {}, 'no summary.json (the run has not finished)'));
    return;
  }
  var head = NBV.element('tr');
  head.appendChild(NBV.element('th', {'class': 'key'}, 'key'));
  head.appendChild(NBV.element('th', {}, 'value'));
  table.appendChild(head);
  Object.keys(object).forEach(function (key) {
    var row = NBV.element('tr', {'data-key': key});
    row.appendChild(NBV.element('td', {'class': 'key'}, key));
    row.appendChild(NBV.element('td', {'data-value': JSON.stringify(object[key])},
                                NBV.format(object[key])));
    table.appendChild(row);
  });
};

// Plotly's options for every plot: no logo, no link to the cloud.
NBV.plotConfig = {displaylogo: false, showLink: false, responsive: false,
                  modeBarButtonsToRemove: ['sendDataToCloud']};

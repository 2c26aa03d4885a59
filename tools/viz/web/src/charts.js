// The strip chart: the last 30 s of clearance, TCP speed, planning time and loop latency, one
// uPlot per quantity, x in seconds before the frame's instant.
import uPlot from 'uplot';

const kPanels = [
  {
    title: 'clearance [m]',
    series: [['clearance_m', 'robot-obstacle', '#22c55e'], ['plan_clearance_m', 'plan min', '#60a5fa'], ['separation_m', 'separation', '#f97316']],
  },
  { title: 'TCP speed [m/s]', series: [['tcp_speed_m_s', 'TCP', '#22c55e']] },
  { title: 'planning time [ms]', series: [['plan_ms', 'plan step', '#a78bfa']] },
  { title: 'torque loop latency p99 [ms]', series: [['loop_latency_p99_ms', 'p99', '#f472b6']] },
];

export class Charts {
  constructor(container) {
    this.plots = kPanels.map((panel) => {
      const opts = {
        title: panel.title,
        width: 360,
        height: 130,
        scales: { x: { time: false } },
        axes: [{ stroke: '#9ca3af', grid: { stroke: '#262e38' } }, { stroke: '#9ca3af', grid: { stroke: '#262e38' }, size: 50 }],
        series: [{ label: 't [s]' }, ...panel.series.map(([, label, stroke]) => ({ label, stroke, width: 1.5, spanGaps: false }))],
        legend: { live: false },
      };
      return { panel, plot: new uPlot(opts, [[], ...panel.series.map(() => [])], container) };
    });
  }

  // Series a chart does not carry (a recording has no plans, the live view no exact clearance)
  // stay empty.
  draw(chart) {
    const none = chart.t_s.map(() => null);
    for (const { panel, plot } of this.plots) plot.setData([chart.t_s, ...panel.series.map(([key]) => chart[key] || none)]);
  }
}

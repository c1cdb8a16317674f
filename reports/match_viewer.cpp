#include "reports/match_viewer.h"

#include "reports/html.h"

namespace isoring::reports {

std::string match_viewer_html(const std::string& id, const std::string& scene_json) {
  // "</" cannot end the script element early when written as "<\/".
  std::string safe;
  for (size_t i = 0; i < scene_json.size(); ++i) {
    if (scene_json[i] == '<' && i + 1 < scene_json.size() && scene_json[i + 1] == '/')
      safe += "<\\";
    else
      safe += scene_json[i];
  }
  return "<canvas class=\"view\" width=\"1200\" height=\"600\" data-scene=\"" + html_escape(id) +
         "\"></canvas>\n<script type=\"application/json\" id=\"" + html_escape(id) + "\">" + safe + "</script>\n";
}

const char* match_viewer_script() {
  return R"JS(
document.querySelectorAll('canvas.view').forEach(function (canvas) {
  var scene = JSON.parse(document.getElementById(canvas.dataset.scene).textContent);
  var ctx = canvas.getContext('2d');
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  scene.shapes.forEach(function (pts) { pts.forEach(function (p) {
    for (var k = 0; k < 3; ++k) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); } }); });
  var c = [0, 1, 2].map(function (k) { return (lo[k] + hi[k]) / 2; });
  var size = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-9);
  var yaw = 0, pitch = 0, zoom = 1, drag = null;
  function project(p) {  // turn about the scene centre: yaw about y, then pitch about x
    var x = p[0] - c[0], y = p[1] - c[1], z = p[2] - c[2];
    var x1 = Math.cos(yaw) * x + Math.sin(yaw) * z, z1 = -Math.sin(yaw) * x + Math.cos(yaw) * z;
    var y2 = Math.cos(pitch) * y - Math.sin(pitch) * z1, z2 = Math.sin(pitch) * y + Math.cos(pitch) * z1;
    var s = 0.95 * zoom * canvas.width / size;
    return [canvas.width / 2 + s * x1, canvas.height / 2 - s * y2, z2, s];
  }
  function draw() {
    ctx.fillStyle = '#fff'; ctx.fillRect(0, 0, canvas.width, canvas.height);
    var dots = [];
    scene.shapes.forEach(function (pts) { pts.forEach(function (p) { dots.push(project(p)); }); });
    dots.sort(function (a, b) { return a[2] - b[2]; });
    dots.forEach(function (d) {  // nearer points darker
      var g = Math.round(215 - 90 * Math.max(0, Math.min(1, (d[2] / size + 0.5))));
      ctx.fillStyle = 'rgb(' + g + ',' + g + ',' + g + ')'; ctx.fillRect(d[0] - 1, d[1] - 1, 2, 2);
    });
    ctx.globalAlpha = 0.8; ctx.lineWidth = 1.2;
    scene.segments.forEach(function (s) {
      var a = project(s[0]), b = project(s[1]);
      ctx.strokeStyle = s[2]; ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    });
    ctx.globalAlpha = 1;
    scene.spheres.map(function (s) { return [project(s[0]), s[1], s[2]]; })
      .sort(function (a, b) { return a[0][2] - b[0][2]; })
      .forEach(function (s) {
        ctx.fillStyle = s[2]; ctx.beginPath(); ctx.arc(s[0][0], s[0][1], Math.max(2, s[1] * s[0][3]), 0, 2 * Math.PI); ctx.fill();
      });
  }
  canvas.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY, yaw, pitch]; });
  window.addEventListener('mouseup', function () { drag = null; });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    yaw = drag[2] + (e.clientX - drag[0]) * 0.01; pitch = drag[3] + (e.clientY - drag[1]) * 0.01; draw();
  });
  canvas.addEventListener('wheel', function (e) { e.preventDefault(); zoom *= e.deltaY < 0 ? 1.1 : 1 / 1.1; draw(); });
  draw();
  canvas.setAttribute('data-drawn', String(scene.spheres.length));
});
)JS";
}

}  // namespace isoring::reports

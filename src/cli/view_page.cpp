// The page of `mrfmesh view` (view_page.h).
#include "cli/view_page.h"

#include <nlohmann/json.hpp>

#include "cli/viewer_assets.h"
#include "mrfmesh/errors.h"

namespace mrfmesh::cli {
namespace {

// JSON that can sit inside a <script> element: <, > and & only occur inside JSON strings,
// where their \u escapes mean the same, and no "</script>" can end the element early.
std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

nlohmann::json mesh_json(const ViewMesh& m) {
  std::vector<float> positions;
  positions.reserve(3 * static_cast<size_t>(m.mesh.num_vertices()));
  for (int v = 0; v < m.mesh.num_vertices(); ++v)
    for (int k = 0; k < 3; ++k) positions.push_back(static_cast<float>(m.mesh.V(v, k)));
  std::vector<int> faces(m.mesh.F.data(), m.mesh.F.data() + m.mesh.F.size());
  return {{"name", m.name}, {"vertices", m.mesh.num_vertices()}, {"faces", m.mesh.num_faces()},
          {"positions", positions}, {"indices", faces}};
}

// The page's script: builds one three.js scene per mesh, all drawn from one camera that
// every view's OrbitControls moves (linked cameras), and fills #info from the data.
constexpr const char* kScript = R"JS(
const data = JSON.parse(document.getElementById('mrfmesh-data').textContent);
const info = document.getElementById('info');
const line = (text) => { const p = document.createElement('div'); p.textContent = text; info.appendChild(p); };
data.meshes.forEach((m, i) => line(`${i === 0 ? 'A' : 'B'}: ${m.name}: ${m.vertices} vertices, ${m.faces} faces`));
if (data.ridges_source) line(`ridges: ${data.ridges_source}: ${data.ridges.length / 2} edges`);
if (data.comparison) line(data.comparison);
const views = document.getElementById('views');
const camera = new THREE.PerspectiveCamera(40, 1, 1e-3, 1e6);
const box = new THREE.Box3();
const renderers = [];
const lights = [];
const scenes = data.meshes.map((m) => {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(m.positions, 3));
  geometry.setIndex(m.indices);
  const flat = geometry.toNonIndexed();
  flat.computeVertexNormals();
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.Mesh(flat, new THREE.MeshPhongMaterial({color: 0x9fb6cd, flatShading: true, side: THREE.DoubleSide})));
  if (data.ridges.length) {
    const pts = [];
    for (const v of data.ridges) pts.push(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
    const lines = new THREE.BufferGeometry();
    lines.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    scene.add(new THREE.LineSegments(lines, new THREE.LineBasicMaterial({color: 0xd62728})));
  }
  scene.add(new THREE.AmbientLight(0xffffff, 0.35));
  const light = new THREE.DirectionalLight(0xffffff, 0.8);  // a headlight: follows the camera in draw()
  scene.add(light);
  lights.push(light);
  geometry.computeBoundingBox();
  box.union(geometry.boundingBox);
  const view = document.createElement('div');
  view.className = 'view';
  const title = document.createElement('div');
  title.className = 'title';
  title.textContent = m.name;
  view.appendChild(title);
  views.appendChild(view);
  const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  view.appendChild(renderer.domElement);
  renderers.push([renderer, view]);
  return scene;
});
const center = box.getCenter(new THREE.Vector3());
const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-9);
camera.position.copy(center).add(new THREE.Vector3(0.9, 0.7, 1.2).normalize().multiplyScalar(3 * radius));
camera.near = radius / 100;
camera.far = radius * 100;
const controls = renderers.map(([r]) => {
  const c = new THREE.OrbitControls(camera, r.domElement);
  c.target.copy(center);
  c.update();
  return c;
});
function draw() {
  renderers.forEach(([r, view], i) => {
    const w = view.clientWidth, h = view.clientHeight;
    if (r.domElement.width !== w || r.domElement.height !== h) r.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    lights[i].position.copy(camera.position);
    lights[i].target.position.copy(controls[i] ? controls[i].target : center);
    lights[i].target.updateMatrixWorld();
    r.render(scenes[i], camera);
  });
}
controls.forEach((c) => c.addEventListener('change', () => { controls.forEach((o) => { o.target.copy(c.target); }); draw(); }));
window.addEventListener('resize', draw);
draw();
document.getElementById('status').textContent = 'drawn';
)JS";

}  // namespace

std::string view_html(const ViewPage& page) {
  if (three_js().empty() || orbit_controls_js().empty())
    throw InputError("this mrfmesh was built without its WebGL library: run `npm ci` in viewer/ and rebuild");
  nlohmann::json data;
  data["meshes"] = nlohmann::json::array();
  for (const ViewMesh& m : page.meshes) data["meshes"].push_back(mesh_json(m));
  std::vector<int> ridges;
  for (const auto& e : page.ridges) ridges.insert(ridges.end(), e.begin(), e.end());
  data["ridges"] = ridges;
  data["ridges_source"] = page.ridges_source;
  if (page.comparison) {
    const Comparison& c = *page.comparison;
    std::string text = "B against A: mean distance " + std::to_string(c.symmetric.mean / c.reference_mean_edge) +
                       " l, Hausdorff " + std::to_string(c.symmetric.hausdorff / c.reference_mean_edge) + " l";
    if (c.normal_error_deg) text += ", mean normal error " + std::to_string(*c.normal_error_deg) + " deg";
    data["comparison"] = text;
  }
  std::string html;
  html += "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>mrfmesh view</title>\n<style>\n"
          "html,body{margin:0;height:100%;font:13px sans-serif;background:#fff;color:#222}\n"
          "#info{padding:6px 8px;height:64px;overflow:auto;box-sizing:border-box}\n"
          "#views{display:flex;height:calc(100% - 64px)}\n"
          ".view{flex:1;position:relative;min-width:0;border-left:1px solid #ddd}\n"
          ".view canvas{width:100%;height:100%;display:block}\n"
          ".title{position:absolute;left:6px;top:4px;color:#555;pointer-events:none}\n"
          "#status{display:none}\n</style></head>\n<body><div id=\"info\"></div><div id=\"views\"></div>"
          "<div id=\"status\">loading</div>\n<script>";
  html += three_js();
  html += "</script>\n<script>";
  html += orbit_controls_js();
  html += "</script>\n<script id=\"mrfmesh-data\" type=\"application/json\">";
  html += script_safe_json(data);
  html += "</script>\n<script>";
  html += kScript;
  html += "</script>\n</body></html>\n";
  return html;
}

}  // namespace mrfmesh::cli

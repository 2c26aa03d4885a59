// A pool of capsule meshes under one group. A capsule is a unit cylinder and two unit spheres,
// scaled: unlike a scaled CapsuleGeometry its caps stay round for any radius and length, so one
// geometry serves every capsule and a frame only moves and recolours meshes.
import { CylinderGeometry, Group, Mesh, MeshStandardMaterial, Quaternion, SphereGeometry, Vector3 } from 'three';

const cylinder = new CylinderGeometry(1, 1, 1, 20, 1, true);
const sphere = new SphereGeometry(1, 20, 12);
const yAxis = new Vector3(0, 1, 0);

export class CapsulePool {
  constructor(name, materialOptions) {
    this.group = new Group();
    this.group.name = name;
    this.materialOptions = materialOptions;
    this.items = [];
    this.drawn = 0;
  }

  // rows: [[ax, ay, az, bx, by, bz, radius, ...]]; colorOf(row, i, color) sets each capsule's colour;
  // grow_m is added to every radius (inflation shells).
  update(rows, colorOf, grow_m = 0) {
    while (this.items.length < rows.length) this.items.push(this.makeItem());
    rows.forEach((row, i) => this.place(this.items[i], row, grow_m, colorOf, i));
    for (let i = rows.length; i < this.items.length; ++i) this.items[i].group.visible = false;
    this.drawn = rows.length;
  }

  makeItem() {
    const material = new MeshStandardMaterial({ roughness: 0.6, metalness: 0.05, ...this.materialOptions });
    const group = new Group();
    const body = new Mesh(cylinder, material), capA = new Mesh(sphere, material), capB = new Mesh(sphere, material);
    group.add(body, capA, capB);
    group.userData.capsule = true;
    this.group.add(group);
    return { group, body, capA, capB, material, a: new Vector3(), b: new Vector3(), d: new Vector3(), q: new Quaternion() };
  }

  place(item, row, grow_m, colorOf, i) {
    const r = row[6] + grow_m;
    item.a.set(row[0], row[1], row[2]);
    item.b.set(row[3], row[4], row[5]);
    item.d.subVectors(item.b, item.a);
    const length = item.d.length();
    item.body.visible = length > 1e-6;
    if (item.body.visible) {
      item.q.setFromUnitVectors(yAxis, item.d.clone().divideScalar(length));
      item.body.quaternion.copy(item.q);
      item.body.scale.set(r, length, r);
      item.body.position.addVectors(item.a, item.b).multiplyScalar(0.5);
    }
    item.capA.position.copy(item.a);
    item.capB.position.copy(item.b);
    item.capA.scale.setScalar(r);
    item.capB.scale.setScalar(r);
    colorOf(row, i, item.material.color);
    item.group.visible = true;
  }
}

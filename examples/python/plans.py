#!/usr/bin/env python3
"""Two objects to fetch: which plan (one by one, both at once, ...) has the highest utility?
The table of Fig. 7.15 from Python. (README, "Use": query --objects ... --plans.)

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plans.py
"""

import pathlib

import arplace

root = pathlib.Path(__file__).resolve().parents[2]
scene = arplace.load_scene(str(root / "scenes" / "case_study" / "05_plan_choice.scene.yaml"))
a, b = scene.objects[:2]
result = arplace.query(scene, objects=[a, b], plans=True)
print(f"the place for both {a} and {b}: p = {result.best['p']:.3f}, scheme {result.best['scheme']}")
print(f"plan  p({a})  p({b})  t [s]   u [s]  description")
for plan in result.plans:
    if plan["feasible"]:
        print(f"{plan['plan']:>4}  {plan['p'][0]:6.3f}  {plan['p'][1]:6.3f}  {plan['seconds']:5.1f}  {plan['utility']:6.1f}  "
              f"{plan['description']}")
    else:
        print(f"{plan['plan']:>4}  {'-':>6}  {'-':>6}  {'-':>5}  {'-':>6}  {plan['description']} ({plan['note']})")
choice = result.report["plan_choice"]
print(f"best plan by utility: {choice['by_utility']}; by the two-object threshold rule: {choice['by_threshold']}")

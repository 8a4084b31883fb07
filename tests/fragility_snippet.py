import h5py, matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt
f = h5py.File("cube.h5", "r")
n = f["records/name"].shape[0]                     # records per level
p = f["counts"][0, :, 1, 2] / n                    # case 0: P(displacement > DS3) at each level
plt.plot(f["levels"][:], p, "o"); plt.xlabel("PGA (g)"); plt.ylabel("P(disp > DS3)"); plt.savefig("fragility.png")

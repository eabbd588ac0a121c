import mpmath as mp
mp.mp.dps = 50
T = mp.tan(mp.pi/8)**2
def fit(deg, n=400):
    # atan(w) = w + w^3 P(w^2); fit P(t) = (atan(sqrt t) - sqrt t)/(t sqrt t), weighted for relative error of atan
    nodes = [T*(1+mp.cos(mp.pi*(j+0.5)/n))/2 for j in range(n)]
    A=[];b=[]
    for t in nodes:
        if t == 0: continue
        w = mp.sqrt(t)
        target = (mp.atan(w)-w)/(t*w)
        wt = t*w/mp.atan(w)   # relative-error weight
        A.append([wt*t**k for k in range(deg+1)]); b.append(wt*target)
    A=mp.matrix(A); b=mp.matrix(b)
    c = mp.lu_solve(A.T*A, A.T*b)
    # max rel err with float64 coefficients
    cf=[float(c[k]) for k in range(deg+1)]
    err=0
    for j in range(2000):
        w = mp.mpf(j+1)/2000*mp.sqrt(T)
        t=w*w
        p=sum(mp.mpf(cf[k])*t**k for k in range(deg+1))
        v = w + w*t*p
        err=max(err, abs(v-mp.atan(w))/mp.atan(w))
    return cf, err
for d in range(8,14):
    cf,e=fit(d); print(d, mp.nstr(e,5))
    if e < 2e-17: print(repr(cf)); break

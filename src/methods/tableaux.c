/* Butcher tableaux. Sources: Hairer, Norsett, Wanner, Solving Ordinary Differential
 * Equations I (2nd ed., 1993), sec. II.1 (Euler, Runge's midpoint, Heun 3, Kutta's classical
 * RK4, table 1.2). */
#include <stddef.h>

#include "tableaux.h"

static const double euler_a[] = {0.0};
static const double euler_b[] = {1.0};
static const double euler_c[] = {0.0};
const ch_butcher ch_tableau_euler = {"euler", 1, 1, 1, euler_a, euler_b, euler_c};

static const double mid_a[] = {0.0, 0.0, 0.5, 0.0};
static const double mid_b[] = {0.0, 1.0};
static const double mid_c[] = {0.0, 0.5};
const ch_butcher ch_tableau_midpoint = {"midpoint", 2, 2, 1, mid_a, mid_b, mid_c};

static const double heun3_a[] = {0.0, 0.0, 0.0, 1.0 / 3.0, 0.0, 0.0, 0.0, 2.0 / 3.0, 0.0};
static const double heun3_b[] = {0.25, 0.0, 0.75};
static const double heun3_c[] = {0.0, 1.0 / 3.0, 2.0 / 3.0};
const ch_butcher ch_tableau_heun3 = {"heun3", 3, 3, 1, heun3_a, heun3_b, heun3_c};

static const double rk4_a[] = {0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0,
                               0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
static const double rk4_b[] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
static const double rk4_c[] = {0.0, 0.5, 0.5, 1.0};
const ch_butcher ch_tableau_rk4 = {"rk4", 4, 4, 1, rk4_a, rk4_b, rk4_c};

/* Gauss-Legendre collocation, s = 1, 2, 3 stages, order 2s: nodes at the zeros of the shifted
 * Legendre polynomial P_s(2c - 1). Coefficients: Butcher, Math. Comp. 18 (1964) 50-64;
 * Hairer, Wanner, Solving ODEs II (2nd ed., 1996), sec. IV.5 (Gauss methods). The square
 * roots are written to 32 digits so that every entry is a constant expression rounded once. */
#define CH_SQRT3 1.7320508075688772935274463415059
#define CH_SQRT15 3.8729833462074168851792653997824

static const double gauss2_a[] = {0.5};
static const double gauss2_b[] = {1.0};
static const double gauss2_c[] = {0.5};
const ch_butcher ch_tableau_gauss2 = {"gauss2", 1, 2, 0, gauss2_a, gauss2_b, gauss2_c};

static const double gauss4_a[] = {0.25, 0.25 - CH_SQRT3 / 6.0, 0.25 + CH_SQRT3 / 6.0, 0.25};
static const double gauss4_b[] = {0.5, 0.5};
static const double gauss4_c[] = {0.5 - CH_SQRT3 / 6.0, 0.5 + CH_SQRT3 / 6.0};
const ch_butcher ch_tableau_gauss4 = {"gauss4", 2, 4, 0, gauss4_a, gauss4_b, gauss4_c};

static const double gauss6_a[] = {
    5.0 / 36.0,                   2.0 / 9.0 - CH_SQRT15 / 15.0, 5.0 / 36.0 - CH_SQRT15 / 30.0,
    5.0 / 36.0 + CH_SQRT15 / 24.0, 2.0 / 9.0,                   5.0 / 36.0 - CH_SQRT15 / 24.0,
    5.0 / 36.0 + CH_SQRT15 / 30.0, 2.0 / 9.0 + CH_SQRT15 / 15.0, 5.0 / 36.0};
static const double gauss6_b[] = {5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0};
static const double gauss6_c[] = {0.5 - CH_SQRT15 / 10.0, 0.5, 0.5 + CH_SQRT15 / 10.0};
const ch_butcher ch_tableau_gauss6 = {"gauss6", 3, 6, 0, gauss6_a, gauss6_b, gauss6_c};

/* Cooper and Verner's eleven-stage method of order 8: G. J. Cooper, J. H. Verner, Some explicit
 * Runge-Kutta methods of high order, SIAM J. Numer. Anal. 9 (1972) 389-405 (also in Butcher,
 * Numerical Methods for ODEs, 3rd ed., sec. 33). Nodes 1/2 and (7 -+ sqrt 21) / 14; rows are
 * listed by their non-zero entries, the rest of the strictly lower triangle is zero. */
#define CH_SQRT21 4.5825756949558400065880471937280
#define S21 CH_SQRT21
static const double cv8_a[121] = {
    /* 1 */ 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 2 */ 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 3 */ 0.25, 0.25, 0, 0, 0, 0, 0, 0, 0, 0, 0,
    /* 4 */ 1.0 / 7.0, (-7.0 - 3.0 * S21) / 98.0, (21.0 + 5.0 * S21) / 49.0, 0, 0, 0, 0, 0, 0, 0,
    0,
    /* 5 */ (11.0 + S21) / 84.0, 0, (18.0 + 4.0 * S21) / 63.0, (21.0 - S21) / 252.0, 0, 0, 0, 0,
    0, 0, 0,
    /* 6 */ (5.0 + S21) / 48.0, 0, (9.0 + S21) / 36.0, (-231.0 + 14.0 * S21) / 360.0,
    (63.0 - 7.0 * S21) / 80.0, 0, 0, 0, 0, 0, 0,
    /* 7 */ (10.0 - S21) / 42.0, 0, (-432.0 + 92.0 * S21) / 315.0, (633.0 - 145.0 * S21) / 90.0,
    (-504.0 + 115.0 * S21) / 70.0, (63.0 - 13.0 * S21) / 35.0, 0, 0, 0, 0, 0,
    /* 8 */ 1.0 / 14.0, 0, 0, 0, (14.0 - 3.0 * S21) / 126.0, (13.0 - 3.0 * S21) / 63.0,
    1.0 / 9.0, 0, 0, 0, 0,
    /* 9 */ 1.0 / 32.0, 0, 0, 0, (91.0 - 21.0 * S21) / 576.0, 11.0 / 72.0,
    (-385.0 - 75.0 * S21) / 1152.0, (63.0 + 13.0 * S21) / 128.0, 0, 0, 0,
    /* 10 */ 1.0 / 14.0, 0, 0, 0, 1.0 / 9.0, (-733.0 - 147.0 * S21) / 2205.0,
    (515.0 + 111.0 * S21) / 504.0, (-51.0 - 11.0 * S21) / 56.0, (132.0 + 28.0 * S21) / 245.0, 0,
    0,
    /* 11 */ 0, 0, 0, 0, (-42.0 + 7.0 * S21) / 18.0, (-18.0 + 28.0 * S21) / 45.0,
    (-273.0 - 53.0 * S21) / 72.0, (301.0 + 53.0 * S21) / 72.0, (28.0 - 28.0 * S21) / 45.0,
    (49.0 - 7.0 * S21) / 18.0, 0};
static const double cv8_b[11] = {1.0 / 20.0, 0, 0, 0, 0, 0, 0, 49.0 / 180.0, 16.0 / 45.0,
                                 49.0 / 180.0, 1.0 / 20.0};
static const double cv8_c[11] = {0,
                                 0.5,
                                 0.5,
                                 (7.0 + S21) / 14.0,
                                 (7.0 + S21) / 14.0,
                                 0.5,
                                 (7.0 - S21) / 14.0,
                                 (7.0 - S21) / 14.0,
                                 0.5,
                                 (7.0 + S21) / 14.0,
                                 1.0};
#undef S21
const ch_butcher ch_tableau_cooper_verner8 = {"cooper-verner8", 11, 8, 1, cv8_a, cv8_b, cv8_c};

/* Dormand-Prince 8(5,3), 12 stages (Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., sec. II.10,
 * and their code DOP853 of 1993): c, a, b; the embedded estimators' weights err5 (order 5)
 * and bhh (b - bhh is the order-3 estimator). The digits are those of the published code. */
static const double dop853_c[12] = {
    0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510, 0.281649658092772603273242802490,
    0.333333333333333333333333333333, 0.25, 0.307692307692307692307692307692,
    0.651282051282051282051282051282, 0.6, 0.857142857142857142857142857142, 1.0};
static const double dop853_a[144] = {
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    5.26001519587677318785587544488e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0.0, 0.0, 0.0, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.95875854768068491816892993775e-2, 0.0,
    8.87627564304205475450678981324e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
    9.24834003261792003115737966543e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
    1.25467687566822425016691814123e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.7109375e-2, 0.0, 0.0,
    1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2, 0.0,
    0.0, 0.0, 0.0, 0.0, 0.0, 3.70920001185047927108779319836e-2, 0.0, 0.0,
    1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1,
    -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3, 0.0, 0.0, 0.0, 0.0,
    0.0, 6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
    -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
    2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1, 0.0, 0.0, 0.0, 0.0,
    4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
    -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
    1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
    -2.03312017085086261358222928593e-2, 0.0, 0.0, 0.0, -9.3714243008598732571704021658e-1, 0.0,
    0.0, 5.18637242884406370830023853209, 1.09143734899672957818500254654,
    -8.14978701074692612513997267357, -1.85200656599969598641566180701e1,
    2.27394870993505042818970056734e1, 2.49360555267965238987089396762,
    -3.0467644718982195003823669022, 0.0, 0.0, 2.27331014751653820792359768449, 0.0, 0.0,
    -1.05344954667372501984066689879e1, -2.00087205822486249909675718444,
    -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1,
    -2.85899827713502369474065508674, -8.87285693353062954433549289258,
    1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1, 0.0};
static const double dop853_b[12] = {
    5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566,
    1.89151789931450038304281599044, -5.8012039600105847814672114227,
    3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2};
static const double dop853_err5[12] = {
    0.1312004499419488073250102996e-1, 0.0, 0.0, 0.0, 0.0, -0.1225156446376204440720569753e1,
    -0.4957589496572501915214079952, 0.1664377182454986536961530415e1,
    -0.3503288487499736816886487290, 0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1, -0.2235530786388629525884427845e-1};
static const double dop853_bhh[12] = {
    0.244094488188976377952755905512, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    0.733846688281611857341361741547, 0.0, 0.0, 0.220588235294117647058823529412e-1};
const ch_butcher ch_tableau_dop853 = {"dop853", 12, 8, 1, dop853_a, dop853_b, dop853_c};
const double *const ch_dop853_err5 = dop853_err5;
const double *const ch_dop853_bhh = dop853_bhh;

const ch_butcher *const ch_tableaux_all[] = {&ch_tableau_euler, &ch_tableau_midpoint,
                                             &ch_tableau_heun3, &ch_tableau_rk4,
                                             &ch_tableau_cooper_verner8, &ch_tableau_dop853,
                                             &ch_tableau_gauss2, &ch_tableau_gauss4,
                                             &ch_tableau_gauss6, NULL};
